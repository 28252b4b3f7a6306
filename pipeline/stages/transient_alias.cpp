#include "pipeline/stages/transient_alias.h"

#include <algorithm>

#include "pipeline/core/error.h"

namespace strandlab {

AliasPlan plan_transient_aliasing(std::vector<TransientUse> uses, VkDeviceSize alignment) {
    if (alignment == 0) fail("internal: transient aliasing with alignment 0");
    auto up = [&](VkDeviceSize v) { return (v + alignment - 1) / alignment * alignment; };
    std::sort(uses.begin(), uses.end(), [](const TransientUse& a, const TransientUse& b) {
        return a.bytes != b.bytes ? a.bytes > b.bytes : a.name < b.name;
    });
    AliasPlan plan;
    for (const TransientUse& u : uses) {
        if (u.first > u.last) fail("internal: transient '{}' ends (pass {}) before it starts ({})", u.name, u.last, u.first);
        // The byte ranges taken by placed transients alive at the same time, by offset.
        std::vector<std::pair<VkDeviceSize, VkDeviceSize>> busy;
        for (const TransientPlacement& p : plan.placements)
            if (p.use.first <= u.last && u.first <= p.use.last) busy.push_back({p.offset, p.offset + up(p.use.bytes)});
        std::sort(busy.begin(), busy.end());
        VkDeviceSize at = 0;
        const VkDeviceSize need = up(u.bytes);
        for (auto& [lo, hi] : busy) {
            if (at + need <= lo) break;  // fits in the gap before this range
            at = std::max(at, up(hi));
        }
        plan.placements.push_back({u, at});
        plan.heap_bytes = std::max(plan.heap_bytes, at + need);
    }
    return plan;
}

}  // namespace strandlab
