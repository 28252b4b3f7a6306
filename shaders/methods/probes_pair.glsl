// The probes a vertex's lookup reads: k at or before vertex v on its strand, and k1 the next
// one where v lies strictly between them (weight w > 0), else k itself. probes_lookup
// interpolates the two; probes_mark raises exactly these for the listed trace. Declare
// probe_vertex[] and vertex_probe[] before including.
#ifndef STRANDLAB_PROBES_PAIR_GLSL
#define STRANDLAB_PROBES_PAIR_GLSL
float probes_pair(uint v, uint probe_total, out uint k, out uint k1) {
    // Every strand's last vertex is a probe, so w > 0 only within the strand.
    k = vertex_probe[v];
    uint a = probe_vertex[k];
    float w = 0.0;
    if (v > a && k + 1u < probe_total) {
        uint b = probe_vertex[k + 1u];
        w = b > a ? clamp(float(v - a) / float(b - a), 0.0, 1.0) : 0.0;
    }
    k1 = w > 0.0 ? k + 1u : k;
    return w;
}
#endif
