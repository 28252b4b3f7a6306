// simulate, STAGED 3 (simulation.state = wavefront): LANE_CAP lanes a strand, lane k running
// substep k of each round of LANE_CAP substeps. Vertex i's prediction in substep k needs
// v_i of substep k - 1, which the follow-the-leader chain knows once it has corrected vertex
// i + 1 (v_i takes -damping d_{i+1}); so lane k works on vertex t - 2k at time t, one step
// behind lane k - 1's emission of that vertex, and a round takes n + 2 (LANE_CAP - 1) + 1
// steps where one lane per strand takes LANE_CAP n. The state passes from lane to lane
// through a subgroup shuffle: no per-strand arrays, every lane busy but in the ramps. The
// arithmetic of each (substep, vertex) is simulate.glsl's, in the same order: the same result
// (Simulation.StagedStateGivesTheGlobalMemoryResult). Rounds after the first read the
// previous round's result from the frame's half of sim_pos / sim_vel.
// A lane group runs STRANDS_A_GROUP consecutive strands back to back (WAVEFRONT_STRANDS): each
// lane moves on to the next strand as soon as it is done with one, so the ramps (the first
// lanes idle while the pipeline fills, the last while it drains) are paid once a group instead
// of once a strand. A strand's slots are i = 0..n-1 (0: the root, only its commit), and slot n
// (emitting the last vertex) is the next strand's slot 0; one final slot ends the group.
// Included by simulate.glsl after its bindings and helpers (predict needs a Strand: a
// non-staged one reads rest lengths from `rest`, and the lanes pass x and v themselves).

// Lane 0's input of round 0: vertex i of the committed state (committing the last result on a
// new frame), moved with the head joint's frame change.
void wavefront_read_committed(uint first, uint i, uint dst, out vec3 x, out vec3 v) {
    uint src = prm.counts.w == 1u ? dst + first + i : first + i;
    x = sim_pos[src].xyz;
    v = sim_vel[src].xyz;
    if (prm.counts.w == 1u) {
        sim_pos[first + i] = vec4(x, 0.0);
        sim_vel[first + i] = vec4(v, 0.0);
    }
    if (prm.flags.y == 1u) {
        x = (prm.frame_change * vec4(x, 1.0)).xyz;
        v = mat3(prm.frame_change) * v;
    }
}

// A lane's place in its group's stream of strands: strand j of the group, its slot i.
struct Cursor { uint j; uint first; uint n; uint i; };
// The next strand of the group from strand j on with vertices (strands without any take no slot).
Cursor wavefront_strand(uint s0, uint count, uint j) {
    for (; j < count; ++j) {
        uvec2 r = ranges[s0 + j];
        if (r.y > 0u) return Cursor(j, r.x, r.y, 0u);
    }
    return Cursor(count, 0u, 0u, 0u);
}

void simulate_wavefront() {
    const uint L = LANE_CAP;  // lanes a strand (a power of two dividing the subgroup)
    uint k = gl_SubgroupInvocationID % L;
    uint group = gl_WorkGroupID.x * (gl_WorkGroupSize.x / L) + gl_SubgroupID * (gl_SubgroupSize / L) +
                 gl_SubgroupInvocationID / L;
    uint s0 = group * STRANDS_A_GROUP;
    uint count = s0 < prm.counts.x ? min(STRANDS_A_GROUP, prm.counts.x - s0) : 0u;
    uint slots = 0u;  // the group's slots: every strand's n, and the final one
    for (uint j = 0u; j < count; ++j) slots += ranges[s0 + j].y;
    if (slots > 0u) slots += 1u;
    uint dst = prm.counts.y;
    uint steps = subgroupMax(slots) + 2u * (L - 1u);  // uniform: every lane takes each shuffle
    float dt = prm.gravity_dt.w;
    float damping = prm.wind_time.z;
    float drag = exp(-prm.wind_time.w * dt);
    const bool skip_test = prm.flags.z == 1u && prm.sdf_dims.w != 0u;
    for (uint r0 = 0u; r0 < prm.counts.z; r0 += L) {
        uint in_round = min(L, prm.counts.z - r0);
        bool mine = k < in_round && slots > 0u;
        bool writer = k == in_round - 1u;
        bool last_round = r0 + L >= prm.counts.z;
        float t_sim = prm.wind_time.y + float(r0 + k) * dt;
        vec3 in_x = vec3(0.0), in_v = vec3(0.0);  // lane k - 1's emission of the step before
        Cursor c = wavefront_strand(s0, count, 0u);
        vec3 prev_p = vec3(0.0), prev_x = vec3(0.0), last_v = vec3(0.0);
        for (uint t = 0u; t < steps; ++t) {
            vec3 em_x = vec3(0.0), em_v = vec3(0.0);
            bool emits = false;
            uint em_g = 0u;  // the emitted vertex (index into the groom)
            if (mine && t >= 2u * k && c.j < count) {
                if (c.i == c.n) {  // the last vertex (the root alone when n is 1)
                    em_x = prev_p;
                    em_v = last_v;
                    emits = true;
                    em_g = c.first + c.n - 1u;
                    c = wavefront_strand(s0, count, c.j + 1u);  // this slot is the next strand's root
                }
                if (c.j < count && c.i == 0u) {  // the root: its commit, and the strand's state
                    if (k == 0u && r0 == 0u) {
                        vec3 x0, v0;
                        wavefront_read_committed(c.first, 0u, dst, x0, v0);
                    }
                    prev_p = rest[c.first].xyz;
                    prev_x = prev_p;
                    last_v = vec3(0.0);
                } else if (c.j < count) {
                    uint u = c.i;
                    vec3 x = in_x, v = in_v;
                    if (k == 0u) {
                        if (r0 == 0u) {
                            wavefront_read_committed(c.first, u, dst, x, v);
                        } else {
                            x = sim_pos[dst + c.first + u].xyz;
                            v = sim_vel[dst + c.first + u].xyz;
                        }
                    }
                    Strand st = Strand(false, 0u, dst + c.first);  // predict's reads: rest lengths only
                    Ahead cur = predict_from(x, v, st, u, c.first, t_sim, drag, skip_test);
                    vec3 q = prev_p + cur.len * safe_dir(cur.p - prev_p);
                    if (!(skip_test && cur.d_pred - 1.7320508 * length(q - cur.p) >= prm.collision.x)) q = collide(q);
                    q = prev_p + cur.len * safe_dir(q - prev_p);
                    vec3 d = q - cur.p;
                    // Vertex u - 1 is done: its position, and its velocity now that d_u is known
                    // (the root keeps zero).
                    em_x = prev_p;
                    em_v = u > 1u ? (prev_p - prev_x) / dt - damping * d / dt : vec3(0.0);
                    emits = true;
                    em_g = c.first + u - 1u;
                    prev_x = x;
                    prev_p = q;
                    if (u == c.n - 1u) last_v = (q - x) / dt;
                }
                if (c.j < count) c.i += 1u;
            }
            vec3 up_x = subgroupShuffleUp(em_x, 1u), up_v = subgroupShuffleUp(em_v, 1u);
            if (emits && writer) {
                sim_pos[dst + em_g] = vec4(em_x, 0.0);
                sim_vel[dst + em_g] = vec4(em_v, 0.0);
                if (last_round && prm.flags.x == 1u) positions[em_g].xyz = em_x;
            }
            in_x = up_x;
            in_v = up_v;
        }
        // The next round's lane 0 reads what this round's writers wrote.
        subgroupMemoryBarrierBuffer();
        subgroupBarrier();
    }
}
