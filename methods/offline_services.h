// What the full binary's offline side (Embree, OpenVDB, OpenEXR, assimp) adds to the
// runtime, as one object installed once at start-up: by install_offline_side()
// (methods/reference/commands.cpp), which the `strandlab` CLI and the tests alike call, so
// both get the same services. strandlab-rt installs nothing: every field is empty and the
// code that needs one says that it needs the full binary.
#pragma once
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "methods/baked_sh.h"
#include "methods/density_volume.h"
#include "methods/visibility_method.h"
#include "pipeline/core/sdf_grid.h"
#include "pipeline/io/groom_io.h"
#include "pipeline/io/image_io.h"

namespace strandlab {

// An offline bake of a configured method's data into `out` (plus what the bake measured,
// returned as JSON for OUT.json); `threads` 0 = all cores.
using OfflineBake = std::function<nlohmann::json(const VisibilityMethod& method, const Scene&, const SceneAssets&,
                                                 const std::filesystem::path& out, uint32_t threads)>;

struct OfflineServices {
    MeshLoader ply_loader;          // .ply meshes (assimp)
    LinearImageWriter image_writer; // renders as EXR (else PFM)
    DensityVdbWriter vdb_writer;    // `dump_vdb` of volume-raymarch (OpenVDB)
    SdfBuilder sdf_builder;         // the simulation's head SDF (OpenVDB; else the CPU fallback)
    BakedShBaker baked_sh_baker;    // baked-sh without a `file`: bakes in-process (Embree)
    // Bakes by the capability a method declares (VisibilityMethod::offline_bake()).
    std::map<std::string, OfflineBake> bakes;
    // Methods whose preparation needs the offline side (exact-visibility).
    std::vector<std::pair<std::string, MethodFactory>> methods;
};

// Installs `s` (its methods registered, its PLY loader given to the mesh loaders). Once
// per process: a second call throws, so nothing can install a different set later.
void install_offline_services(OfflineServices s);
bool offline_services_installed();
// The installed services (empty fields in strandlab-rt).
const OfflineServices& offline_services();

// For tests: replaces the services until destroyed, then puts the previous ones back.
class ScopedOfflineServices {
public:
    explicit ScopedOfflineServices(OfflineServices s);
    ~ScopedOfflineServices();
    ScopedOfflineServices(const ScopedOfflineServices&) = delete;
    ScopedOfflineServices& operator=(const ScopedOfflineServices&) = delete;

private:
    OfflineServices saved_;
};

}  // namespace strandlab
