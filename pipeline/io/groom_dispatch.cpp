// load_groom() and the file helpers the binary loaders share.
#include <algorithm>
#include <cctype>
#include <fstream>
#include <system_error>

#include "pipeline/io/byte_reader.h"
#include "pipeline/io/groom_io.h"

namespace strandlab {

namespace io_detail {

std::vector<uint8_t> read_file_bytes(const std::filesystem::path& file) {
    std::error_code ec;
    const auto status = std::filesystem::status(file, ec);
    if (ec || !std::filesystem::exists(status)) fail_file(file.string(), "cannot open: no such file");
    if (!std::filesystem::is_regular_file(status)) fail_file(file.string(), "cannot open: not a regular file");
    std::ifstream in(file, std::ios::binary);
    if (!in) fail_file(file.string(), "cannot open for reading");
    in.seekg(0, std::ios::end);
    const std::streamoff size = in.tellg();
    if (size < 0) fail_file(file.string(), "cannot read");
    in.seekg(0);
    std::vector<uint8_t> bytes(static_cast<size_t>(size));
    if (size > 0 && !in.read(reinterpret_cast<char*>(bytes.data()), size))
        fail_file(file.string(), "read error after {} of {} bytes", in.gcount(), size);
    return bytes;
}

std::string lower_extension(const std::filesystem::path& file) {
    std::string ext = file.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}

}  // namespace io_detail

Groom load_groom(const std::filesystem::path& file) {
    const std::string ext = io_detail::lower_extension(file);
    if (ext == ".hair") return load_hair(file);
    if (ext == ".tfx") return load_tfx(file);
    if (ext == ".data") return load_hairsalon(file);
    fail_file(file.string(), "unknown groom format '{}' (expected .hair, .tfx or .data)", ext);
}

}  // namespace strandlab
