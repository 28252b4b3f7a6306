#include "methods/offline_services.h"

#include "pipeline/core/error.h"

namespace strandlab {

namespace {
OfflineServices& services() {
    static OfflineServices s;
    return s;
}
bool& installed() {
    static bool b = false;
    return b;
}
}  // namespace

void install_offline_services(OfflineServices s) {
    if (installed()) fail("internal: the offline services are installed once per process");
    installed() = true;
    for (auto& [name, factory] : s.methods) register_method(name, factory);
    register_ply_loader(s.ply_loader);
    services() = std::move(s);
}

bool offline_services_installed() { return installed(); }

const OfflineServices& offline_services() { return services(); }

ScopedOfflineServices::ScopedOfflineServices(OfflineServices s) : saved_(services()) { services() = std::move(s); }
ScopedOfflineServices::~ScopedOfflineServices() { services() = std::move(saved_); }

}  // namespace strandlab
