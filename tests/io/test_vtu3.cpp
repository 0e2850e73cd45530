// The 3D VTU output (io/vtu_writer3.hpp) read back: the appended arrays decompressed, each
// polyhedron cell's face stream closed and outward (its volume by the divergence theorem is
// the core's volume), each crack a polygon of its face's area.
#include "dem/world3.hpp"
#include "io/vtu_writer3.hpp"
#include "specimen/specimen_builder3d.hpp"
#include "specimen/square_grid.hpp"

#include <gtest/gtest.h>
#include <unistd.h>
#include <zlib.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

using namespace thermodem;

namespace {

/// The arrays of a VTK XML file in zlib-compressed appended form, by name, as raw bytes.
std::map<std::string, std::string> read_appended(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream buffer;
    buffer << in.rdbuf();
    const std::string text = buffer.str();
    const std::size_t data = text.find("<AppendedData encoding=\"raw\">\n_") +
                             std::strlen("<AppendedData encoding=\"raw\">\n_");
    std::map<std::string, std::string> arrays;
    for (std::size_t at = text.find("Name=\""); at < data; at = text.find("Name=\"", at + 1)) {
        const std::size_t name_end = text.find('"', at + 6);
        const std::string name = text.substr(at + 6, name_end - at - 6);
        const std::size_t offset_at = text.find("offset=\"", at) + 8;
        std::size_t p = data + std::stoull(text.substr(offset_at));
        std::uint64_t header[3];
        std::memcpy(header, text.data() + p, sizeof header);
        std::vector<std::uint64_t> sizes(header[0]);
        std::memcpy(sizes.data(), text.data() + p + sizeof header, 8 * header[0]);
        p += sizeof header + 8 * header[0];
        std::string bytes;
        for (std::uint64_t b = 0; b < header[0]; ++b) {
            uLongf size = b + 1 == header[0] && header[2] ? header[2] : header[1];
            std::string block(size, '\0');
            EXPECT_EQ(uncompress(reinterpret_cast<Bytef*>(block.data()), &size,
                                 reinterpret_cast<const Bytef*>(text.data() + p), sizes[b]),
                      Z_OK);
            bytes += block.substr(0, size);
            p += sizes[b];
        }
        arrays[name] = bytes;
    }
    return arrays;
}

template <class T> std::vector<T> as(const std::string& bytes) {
    std::vector<T> v(bytes.size() / sizeof(T));
    std::memcpy(v.data(), bytes.data(), bytes.size());
    return v;
}

TEST(Vtu3, PolyhedronCellsAreClosedOutwardAndCracksArePolygons) {
    const specimen::Specimen3 spec =
        specimen::build_specimen3(specimen::cubic_grid(2, 1, 1, 1e-3), 5e-5);
    dem::Material m;
    m.name = "rock";
    dem::World3 w(spec, {0, 0}, {m}, dem::World3Config{});
    w.grains().orientation[1] =
        Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Vec3(1, 2, 3).normalized())) *
        w.grains().orientation[1];
    w.step(); // world vertices of the turned grain; the bond breaks: a crack
    ASSERT_EQ(w.cracks().size(), 1u);

    const std::filesystem::path dir =
        std::filesystem::temp_directory_path() / ("thermodem_vtu3_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    io::write_grains3_vtu((dir / "grains.vtu").string(), w);
    io::write_cracks3_vtu((dir / "cracks.vtu").string(), w);

    auto grains = read_appended((dir / "grains.vtu").string());
    const auto points = as<double>(grains["points"]);
    const auto offsets = as<std::int64_t>(grains["offsets"]);
    const auto faces = as<std::int64_t>(grains["faces"]);
    const auto face_offsets = as<std::int64_t>(grains["faceoffsets"]);
    const auto types = as<std::uint8_t>(grains["types"]);
    ASSERT_EQ(offsets.size(), 2u);
    ASSERT_EQ(face_offsets.size(), 2u);
    EXPECT_EQ(types, (std::vector<std::uint8_t>{42, 42}));
    const auto point = [&](std::int64_t i) {
        return Vec3(points[3 * i], points[3 * i + 1], points[3 * i + 2]);
    };
    std::size_t k = 0;
    for (int cell = 0; cell < 2; ++cell) {
        const std::int64_t face_count = faces[k++];
        double volume = 0.0; // (1/6) Σ over fan triangles of p0 · (p1 × p2)
        for (std::int64_t f = 0; f < face_count; ++f) {
            const std::int64_t n = faces[k];
            for (std::int64_t t = 1; t + 1 < n; ++t)
                volume += point(faces[k + 1])
                              .dot(point(faces[k + 1 + t]).cross(point(faces[k + 2 + t]))) /
                          6.0;
            k += 1 + n;
        }
        EXPECT_EQ(static_cast<std::int64_t>(k), face_offsets[cell]);
        const double core = geometry::volume(spec.grains[cell].core);
        EXPECT_NEAR(volume, core, 1e-12 * core) << "cell " << cell;
    }
    EXPECT_EQ(as<double>(grains["velocity"]).size(), 6u);
    EXPECT_EQ(as<std::int32_t>(grains["broken_bonds"]), (std::vector<std::int32_t>{1, 1}));

    auto cracks = read_appended((dir / "cracks.vtu").string());
    const auto crack_points = as<double>(cracks["points"]);
    ASSERT_EQ(as<std::int64_t>(cracks["offsets"]), (std::vector<std::int64_t>{4}));
    Vec3 area = Vec3::Zero();
    for (int i = 0; i < 4; ++i) {
        const int j = (i + 1) % 4;
        area += 0.5 * Vec3(crack_points[3 * i], crack_points[3 * i + 1], crack_points[3 * i + 2])
                          .cross(Vec3(crack_points[3 * j], crack_points[3 * j + 1],
                                      crack_points[3 * j + 2]));
    }
    EXPECT_NEAR(area.norm(), 1e-6, 1e-15);
    EXPECT_NEAR(as<double>(cracks["area_m2"])[0], 1e-6, 1e-15);
    std::filesystem::remove_all(dir);
}

} // namespace
