#include "methods/unshadowed.h"

namespace strandlab {
nlohmann::json UnshadowedMethod::report() const {
    return {{"offline_s", 0.0},
            {"memory_bytes", 0},
            {"notes", "lights with shadows:false have their transmission lobes (TT, TRT) switched off"}};
}
}  // namespace strandlab
