// `strandlab merge A.exr B.exr ... --out C.exr`: references render as independent sample
// batches (on many machines); their spp-weighted mean is the same estimator as one render
// with all the samples, provided no two batches share a seed.
#include <spdlog/spdlog.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <string>

#include "methods/reference/commands.h"
#include "methods/reference/merge.h"
#include "pipeline/core/error.h"

namespace strandlab {
namespace {

std::string trim(const std::string& s) {
    const size_t b = s.find_first_not_of(" \t"), e = s.find_last_not_of(" \t");
    return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

int64_t parse_spp(const std::string& file, const std::string& text) {
    const std::string s = trim(text);
    int64_t v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size() || s.empty() || v <= 0 || v > std::numeric_limits<int>::max())
        fail_file(file, "attribute spp = '{}' is not a positive integer", text);
    return v;
}

double parse_nonnegative(const std::string& file, const std::string& key, const std::string& text) {
    const std::string s = trim(text);
    double v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size() || s.empty() || !(v >= 0) || !std::isfinite(v))
        fail_file(file, "attribute {} = '{}' is not a non-negative number", key, text);
    return v;
}

// A batch's seeds: "seeds" (an already merged file, comma list) or "seed".
std::vector<std::string> seeds_of(const std::string& file, const ExrAttributes& a) {
    std::vector<std::string> out;
    if (auto it = a.find("seeds"); it != a.end()) {
        size_t start = 0;
        while (start <= it->second.size()) {
            const size_t comma = std::min(it->second.find(',', start), it->second.size());
            const std::string s = trim(it->second.substr(start, comma - start));
            if (s.empty()) fail_file(file, "attribute seeds = '{}' has an empty entry", it->second);
            out.push_back(s);
            start = comma + 1;
        }
    } else if (auto it2 = a.find("seed"); it2 != a.end()) {
        const std::string s = trim(it2->second);
        if (s.empty()) fail_file(file, "attribute seed is empty");
        out.push_back(s);
    }
    return out;
}

// Attributes that identify what was rendered: batches of different renders must not merge.
bool is_identity_key(const std::string& key) { return key == "scene" || key == "kind" || key.find("hash") != std::string::npos; }

std::string format_sum(double v) {
    if (v == std::floor(v) && v < 9007199254740992.0) return fmt::format("{:.0f}", v);  // exact integer counts
    return fmt::format("{}", v);
}

}  // namespace

Image merge_batches(const std::vector<std::pair<Image, int>>& batches, const std::vector<std::string>& names) {
    auto name = [&](size_t i) { return i < names.size() ? names[i] : fmt::format("batch {}", i); };
    if (batches.empty()) fail("merge: no batches given");
    const Image& first = batches[0].first;
    double total = 0;
    for (size_t i = 0; i < batches.size(); ++i) {
        const auto& [img, spp] = batches[i];
        if (spp <= 0) fail_file(name(i), "spp must be positive, got {}", spp);
        if (img.width != first.width || img.height != first.height || img.channels != first.channels)
            fail_file(name(i), "is {}x{}x{} but {} is {}x{}x{}", img.width, img.height, img.channels, name(0), first.width,
                      first.height, first.channels);
        if (img.data.size() != img.pixel_count() * size_t(img.channels))
            fail_file(name(i), "image data holds {} floats, expected {}", img.data.size(), img.pixel_count() * img.channels);
        for (size_t k = 0; k < img.data.size(); ++k)
            if (!std::isfinite(img.data[k]))
                fail_file(name(i), "pixel {} channel {} is {} (not finite)", k / size_t(img.channels), k % size_t(img.channels),
                          img.data[k]);
        total += spp;
    }
    std::vector<double> acc(first.data.size(), 0.0);
    for (const auto& [img, spp] : batches)
        for (size_t k = 0; k < acc.size(); ++k) acc[k] += double(spp) * img.data[k];
    Image out(first.width, first.height, first.channels);
    for (size_t k = 0; k < acc.size(); ++k) out.data[k] = float(acc[k] / total);
    return out;
}

ExrAttributes merge_exr_files(const std::vector<std::filesystem::path>& inputs, const std::filesystem::path& out) {
    if (inputs.size() < 2) fail("merge: at least 2 input batches are needed, got {}", inputs.size());
    std::error_code ec;
    for (size_t i = 0; i < inputs.size(); ++i) {
        if (std::filesystem::exists(out, ec) && std::filesystem::equivalent(inputs[i], out, ec))
            fail_file(out.string(), "output would overwrite input batch {}", inputs[i].string());
        for (size_t j = 0; j < i; ++j)
            if (inputs[i] == inputs[j] || std::filesystem::equivalent(inputs[i], inputs[j], ec))
                fail_file(inputs[i].string(), "given twice: a batch must be merged once");
    }

    std::vector<std::pair<Image, int>> batches;
    std::vector<ExrAttributes> attrs(inputs.size());
    std::vector<std::string> names;
    std::map<std::string, std::string> seed_owner;
    bool all_seeded = true;
    std::vector<std::string> seeds;
    int64_t spp_total = 0;
    for (size_t i = 0; i < inputs.size(); ++i) {
        const std::string file = inputs[i].string();
        names.push_back(file);
        Image img = read_exr(inputs[i], &attrs[i]);
        auto spp = attrs[i].find("spp");
        if (spp == attrs[i].end()) fail_file(file, "has no 'spp' attribute: its weight in the merge is unknown");
        const int64_t n = parse_spp(file, spp->second);
        spp_total += n;
        const std::vector<std::string> s = seeds_of(file, attrs[i]);
        if (s.empty()) all_seeded = false;
        for (const std::string& seed : s) {
            auto [it, fresh] = seed_owner.emplace(seed, file);
            if (!fresh)
                fail_file(file, "seed {} also used by {}: batches with the same seed are not independent", seed, it->second);
            seeds.push_back(seed);
        }
        batches.emplace_back(std::move(img), int(n));
    }
    if (spp_total > std::numeric_limits<int>::max()) fail("merge: total spp {} is too large", spp_total);

    ExrAttributes merged;
    merged["spp"] = std::to_string(spp_total);
    if (all_seeded) {
        std::string list;
        for (const std::string& s : seeds) list += (list.empty() ? "" : ",") + s;
        merged["seeds"] = list;
    } else {
        spdlog::warn("merge: some inputs carry no seed, so their independence cannot be checked; no 'seeds' attribute written");
    }
    // Summed costs, written only when every batch states its own.
    for (const char* key : {"time_s", "rays"}) {
        double sum = 0;
        bool all = true;
        for (size_t i = 0; i < inputs.size(); ++i) {
            auto it = attrs[i].find(key);
            if (it == attrs[i].end()) {
                all = false;
                continue;
            }
            sum += parse_nonnegative(names[i], key, it->second);
        }
        if (all) merged[key] = format_sum(sum);
        else spdlog::warn("merge: not every input has '{}'; it is left out of the merged file", key);
    }
    // Other attributes: kept when all batches agree; identity keys (scene, kind, *hash*) must agree.
    const std::set<std::string> handled = {"spp", "seed", "seeds", "time_s", "rays"};
    std::set<std::string> keys;
    for (const auto& a : attrs)
        for (const auto& [k, v] : a) keys.insert(k);
    for (const std::string& key : keys) {
        if (handled.count(key)) continue;
        const auto first = attrs[0].find(key);
        bool same = first != attrs[0].end();
        for (size_t i = 1; same && i < attrs.size(); ++i) {
            auto it = attrs[i].find(key);
            same = it != attrs[i].end() && it->second == first->second;
        }
        if (same) merged[key] = attrs[0].at(key);
        else if (is_identity_key(key))
            fail("merge: attribute '{}' differs between the inputs (or is missing in some): they are not batches of one render", key);
        else spdlog::warn("merge: attribute '{}' differs between the inputs; left out of the merged file", key);
    }

    write_exr(out, merge_batches(batches, names), merged, /*half=*/false);
    return merged;
}

void add_merge_command(CLI::App& app) {
    struct Options {
        std::vector<std::string> inputs;
        std::string out;
    };
    auto opts = std::make_shared<Options>();
    CLI::App* cmd = app.add_subcommand("merge", "Merge independent sample batches of a reference (spp-weighted mean)");
    cmd->add_option("inputs", opts->inputs, "Batch EXRs (each with an integer 'spp' attribute and a distinct 'seed')")->required();
    cmd->add_option("--out", opts->out, "Merged EXR")->required();
    cmd->callback([opts] {
        std::vector<std::filesystem::path> in(opts->inputs.begin(), opts->inputs.end());
        const ExrAttributes a = merge_exr_files(in, opts->out);
        spdlog::info("merged {} batches into {}: {} spp", in.size(), opts->out, a.at("spp"));
    });
}

}  // namespace strandlab
