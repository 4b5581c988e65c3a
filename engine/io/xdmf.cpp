#include "io/xdmf.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <tuple>

namespace vibrochute {
namespace {

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string escaped(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '&')
      out += "&amp;";
    else if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '"')
      out += "&quot;";
    else
      out += c;
  }
  return out;
}

// Frame k of the (frames x n x 3) array `dataset`, in Xdmf 3's inline hyperslab syntax
// (file:dataset|start:stride:count:dataspace), which ParaView's Xdmf3 readers follow; its 5.11
// Xdmf3 readers skip a HyperSlab DataItem ("unrecognized array type").
void slab(std::ostream& o, const std::string& h5, const std::string& dataset, std::size_t k, std::size_t frames,
          std::size_t n, const char* indent) {
  o << indent << "<DataItem Dimensions=\"" << n << " 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << h5
    << ":" << dataset << "|" << k << " 0 0:1 1 1:1 " << n << " 3:" << frames << " " << n << " 3</DataItem>\n";
}

void point_set(std::ostream& o, const std::string& h5, const std::string& set, std::size_t k, std::size_t frames,
               double t, std::size_t n, bool spin) {
  const std::string G = "/frames/" + set;
  o << "        <Grid Name=\"" << set << " " << k << "\" GridType=\"Uniform\">\n"
    << "          <Time Value=\"" << num(t) << "\"/>\n"
    << "          <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\" NodesPerElement=\"1\">\n"
    << "            <DataItem Dimensions=\"" << n << "\" NumberType=\"Int\" Precision=\"8\" Format=\"HDF\">" << h5
    << ":" << G << "/vertex</DataItem>\n"
    << "          </Topology>\n"
    << "          <Geometry GeometryType=\"XYZ\">\n";
  slab(o, h5, G + "/position", k, frames, n, "            ");
  o << "          </Geometry>\n"
    << "          <Attribute Name=\"radius\" AttributeType=\"Scalar\" Center=\"Node\">\n"
    << "            <DataItem Dimensions=\"" << n << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << h5
    << ":" << G << "/radius</DataItem>\n"
    << "          </Attribute>\n"
    << "          <Attribute Name=\"id\" AttributeType=\"Scalar\" Center=\"Node\">\n"
    << "            <DataItem Dimensions=\"" << n << "\" NumberType=\"Int\" Precision=\"8\" Format=\"HDF\">" << h5
    << ":" << G << "/id</DataItem>\n"
    << "          </Attribute>\n"
    << "          <Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">\n";
  slab(o, h5, G + "/velocity", k, frames, n, "            ");
  o << "          </Attribute>\n";
  if (spin) {
    o << "          <Attribute Name=\"angular_velocity\" AttributeType=\"Vector\" Center=\"Node\">\n";
    slab(o, h5, G + "/angular_velocity", k, frames, n, "            ");
    o << "          </Attribute>\n";
  }
  o << "        </Grid>\n";
}

}  // namespace

std::string xdmf_path(const std::string& run_file) {
  return std::filesystem::path(run_file).replace_extension(".xdmf").string();
}

void write_xdmf(const FrameReader& frames, const std::string& h5_name, const std::string& out) {
  const std::string partial = out + ".partial";
  {
    std::ofstream o(partial);
    if (!o) throw std::runtime_error(partial + ": cannot write");
    const std::string h5 = escaped(h5_name);
    const std::size_t F = frames.count();
    o << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
      << "<!-- vibrochute frames of " << h5 << ": " << F << " frames, " << frames.n_flowing << " flowing and "
      << frames.n_base << " base grains; lengths in d, time in sqrt(d/g), velocity in sqrt(g d). "
      << "Periodic cell 0 <= x < " << num(frames.box.length) << ", 0 <= y < " << num(frames.box.width) << " -->\n"
      << "<Xdmf Version=\"3.0\">\n  <Domain>\n";
    // One time series per set, so that ParaView shows `flowing` and `base` as named blocks.
    for (const auto& [set, n, spin] : {std::tuple<const char*, std::size_t, bool>{"flowing", frames.n_flowing, true},
                                       {"base", frames.n_base, false}}) {
      if (n == 0) continue;
      o << "    <Grid Name=\"" << set << "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
      for (std::size_t k = 0; k < F; ++k) point_set(o, h5, set, k, F, frames.t[k], n, spin);
      o << "    </Grid>\n";
    }
    o << "  </Domain>\n</Xdmf>\n";
    o.flush();
    if (!o) throw std::runtime_error(partial + ": write failed");
  }
  std::filesystem::rename(partial, out);
}

}  // namespace vibrochute
