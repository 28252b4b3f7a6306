// simulate, STAGED 3 (simulation.state = wavefront): LANE_CAP lanes a strand, lane k running
// substep k of each round of LANE_CAP substeps. Vertex i's prediction in substep k needs
// v_i of substep k - 1, which the follow-the-leader chain knows once it has corrected vertex
// i + 1 (v_i takes -damping d_{i+1}); so lane k works on vertex t - 2k at time t, one step
// behind lane k - 1's emission of that vertex, and a round takes n + 2 (LANE_CAP - 1) + 1
// steps where one lane per strand takes LANE_CAP n. The state passes from lane to lane
// through a subgroup shuffle: no per-strand arrays, every lane busy but in the ramps. The
// arithmetic of each (substep, vertex) is simulate.glsl's, in the same order: the same result
// (Simulation.StagedStateGivesTheGlobalMemoryResult). Rounds after the first read the
// previous round's result from the frame's half of sim_pos / sim_vel. A vertex's rest length
// travels with it: lane 0 reads it in sim_pos.w, the lanes pass it on with x and v, and the
// writers store it back, so no lane reads `rest` but for its strand's root. So does its radius
// in sim_vel.w, which lets the writers store `positions` whole.
// The writers don't store their emissions: they put them in workgroup memory, and every
// OUT_CHUNK steps the strand's lanes store the chunk's OUT_CHUNK vertices together, one
// contiguous run a strand (a warp instruction writes 8 runs of 64 bytes where the writers'
// stores wrote 8 scattered 16-byte halves of 32-byte sectors). The three scattered stores a
// step took 0.235 of hero's 0.275 ms on an H200; stored in chunks, hero takes 0.182 ms on an H100
// where it took 0.340 (results/perf/h200-2026-12-24g/, h100-2026-12-24b/).
// Included by simulate.glsl after its bindings and helpers.

// Round 0 on a new frame: lane 0 commits vertex i's last result (as read) to the committed half.
void wavefront_commit(uint first, uint i, vec4 xl, vec4 vr) {
    if (prm.counts.w == 1u) {
        sim_pos[first + i] = xl;
        sim_vel[first + i] = vr;
    }
}

// Chunks of 2 and 4 lanes' vertices (-DWAVEFRONT_CHUNKS=2, 4) tied and lost on training-long on
// an H200 (0.049 / 0.076 against 0.050 ms; results/perf/h200-2026-12-24g/).
#ifndef WAVEFRONT_CHUNKS
#define WAVEFRONT_CHUNKS 1
#endif
const uint OUT_CHUNK = WAVEFRONT_CHUNKS * LANE_CAP;  // vertices a strand's chunk: WAVEFRONT_CHUNKS a lane
// Slot (strand j of the subgroup, vertex c of the chunk) of subgroup g: g * sg * WAVEFRONT_CHUNKS + j * OUT_CHUNK + c.
const uint OUT_CAP = STAGED == 3u ? gl_WorkGroupSize.x * WAVEFRONT_CHUNKS : 1u;
shared vec4 s_out_pos[OUT_CAP];  // x, rest length
shared vec4 s_out_vel[OUT_CAP];  // v, radius

// Stores the chunk of vertices [c0, c0 + OUT_CHUNK) of the lane's strand that are emitted
// (at most `last`) and in the strand; each lane its WAVEFRONT_CHUNKS of them.
void wavefront_flush(uint slots, uint k, uint c0, uint last, uint first, uint n, uint dst, bool to_positions) {
    subgroupMemoryBarrierShared();
    subgroupBarrier();  // the writers' slots are visible
    for (uint m = 0u; m < WAVEFRONT_CHUNKS; ++m) {
        uint c = m * LANE_CAP + k, v = c0 + c;
        if (v < n && v <= last) {
            vec4 xl = s_out_pos[slots + c], vr = s_out_vel[slots + c];
            sim_pos[dst + first + v] = xl;
            sim_vel[dst + first + v] = vr;
            if (to_positions) positions[first + v] = vec4(xl.xyz, vr.w);
        }
    }
    subgroupBarrier();  // read before the next chunk's writers write
}

void simulate_wavefront() {
    const uint L = LANE_CAP;  // lanes a strand (a power of two dividing the subgroup)
    uint k = gl_SubgroupInvocationID % L;
    uint s = gl_WorkGroupID.x * (gl_WorkGroupSize.x / L) + gl_SubgroupID * (gl_SubgroupSize / L) +
             gl_SubgroupInvocationID / L;
    bool live = s < prm.counts.x;
    uint first = live ? ranges[s].x : 0u, n = live ? ranges[s].y : 0u;
    uint dst = prm.counts.y;
    uint steps = subgroupMax(n) + 2u * (L - 1u) + 1u;  // uniform: every lane takes each shuffle
    float dt = prm.gravity_dt.w, inv_dt = 1.0 / dt;
    float damping = prm.wind_time.z;
    float drag = exp(-prm.wind_time.w * dt);
    const bool skip_test = prm.flags.z == 1u && prm.sdf_dims.w != 0u;
    vec4 root = live ? rest[first] : vec4(0.0);  // w: the root's rest length (0)
    float root_r = live ? sim_vel[first].w : 0.0;
    uint slots = gl_SubgroupID * gl_SubgroupSize * WAVEFRONT_CHUNKS + (gl_SubgroupInvocationID / L) * OUT_CHUNK;
    for (uint r0 = 0u; r0 < prm.counts.z; r0 += L) {
        uint in_round = min(L, prm.counts.z - r0);
        bool mine = live && k < in_round && n > 0u;
        bool writer = k == in_round - 1u;
        bool last_round = r0 + L >= prm.counts.z;
        float t_sim = prm.wind_time.y + float(r0 + k) * dt;
        vec3 in_x = vec3(0.0), in_v = vec3(0.0);  // lane k - 1's emission of the step before
        float in_len = 0.0, in_r = 0.0;
        vec3 prev_p = root.xyz, prev_x = root.xyz, last_v = vec3(0.0);
        float prev_len = root.w, prev_r = root_r;
        // Lane 0 reads vertex t at step t: its loads are issued a step ahead (vertex t + 1 at
        // step t), so their latency overlaps the step's arithmetic instead of stalling the warp.
        // Round 0 reads the committed state (the frame's half when committing), later rounds
        // the frame's half the last round wrote; neither is written at t + 1 this round (the
        // writer is 2 L - 1 vertices behind, the commit copy writes the other half).
        uint src = r0 == 0u && prm.counts.w != 1u ? first : dst + first;
        bool reads = mine && k == 0u;
        vec4 next_xl = vec4(0.0), next_vr = vec4(0.0);
        if (reads) {
            next_xl = sim_pos[src];
            next_vr = sim_vel[src];
        }
        for (uint t = 0u; t < steps; ++t) {
            vec4 cur_xl = next_xl, cur_vr = next_vr;
            if (reads && t + 1u < n) {
                next_xl = sim_pos[src + t + 1u];
                next_vr = sim_vel[src + t + 1u];
            }
            int i = int(t) - 2 * int(k);
            vec3 em_x = vec3(0.0), em_v = vec3(0.0);
            float em_len = 0.0, em_r = 0.0;
            bool emits = false;
            if (reads && i == 0 && r0 == 0u) wavefront_commit(first, 0u, cur_xl, cur_vr);  // the root: only its commit
            if (mine && i >= 1 && i < int(n)) {
                uint u = uint(i);
                vec3 x = in_x, v = in_v;
                float len = in_len, r = in_r;
                if (k == 0u) {  // the state as read, in round 0 committed and moved with the head joint's frame change
                    x = cur_xl.xyz;
                    len = cur_xl.w;
                    v = cur_vr.xyz;
                    r = cur_vr.w;
                    if (r0 == 0u) {
                        wavefront_commit(first, u, cur_xl, cur_vr);
                        if (prm.flags.y == 1u) {
                            x = (prm.frame_change * vec4(x, 1.0)).xyz;
                            v = mat3(prm.frame_change) * v;
                        }
                    }
                }
                Ahead cur = predict_from(x, v, len, t_sim, drag, skip_test);
                vec3 q = prev_p + cur.len * safe_dir(cur.p - prev_p);
                if (!(skip_test && cur.d_pred - 1.7320508 * length(q - cur.p) >= prm.collision.x)) q = collide(q);
                q = prev_p + cur.len * safe_dir(q - prev_p);
                vec3 d = q - cur.p;
                // Vertex i - 1 is done: its position, and its velocity now that d_i is known
                // (the root keeps zero).
                em_x = prev_p;
                em_v = u > 1u ? ((prev_p - prev_x) - damping * d) * inv_dt : vec3(0.0);
                em_len = prev_len;
                em_r = prev_r;
                emits = true;
                prev_x = x;
                prev_p = q;
                prev_len = len;
                prev_r = r;
                if (u == n - 1u) last_v = (q - x) * inv_dt;
            } else if (mine && i == int(n)) {  // the last vertex (the root alone when n is 1)
                em_x = prev_p;
                em_v = last_v;
                em_len = prev_len;
                em_r = prev_r;
                emits = true;
            }
            vec3 up_x = subgroupShuffleUp(em_x, 1u), up_v = subgroupShuffleUp(em_v, 1u);
            float up_len = subgroupShuffleUp(em_len, 1u), up_r = subgroupShuffleUp(em_r, 1u);
            if (emits && writer) {
                uint c = uint(i - 1) % OUT_CHUNK;
                s_out_pos[slots + c] = vec4(em_x, em_len);
                s_out_vel[slots + c] = vec4(em_v, em_r);
            }
            // The writers' vertex this step, the same for every strand of the subgroup.
            int uw = int(t) - 2 * int(in_round - 1u) - 1;
            if (uw >= 0 && (uint(uw) % OUT_CHUNK == OUT_CHUNK - 1u || t == steps - 1u))
                wavefront_flush(slots, k, uint(uw) - uint(uw) % OUT_CHUNK, uint(uw), first, n, dst,
                                last_round && prm.flags.x == 1u);
            in_x = up_x;
            in_v = up_v;
            in_len = up_len;
            in_r = up_r;
        }
        // The next round's lane 0 reads what this round's writers wrote.
        subgroupMemoryBarrierBuffer();
        subgroupBarrier();
    }
}
