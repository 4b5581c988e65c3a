#include "core/hdf5_file.hpp"

#include <algorithm>
#include <stdexcept>

namespace vibrochute {
namespace {

[[noreturn]] void fail(const std::string& file, const std::string& what) {
  throw std::runtime_error(file + ": HDF5: " + what);
}

struct Quiet {  // HDF5 prints its own error stack by default; we report errors ourselves.
  Quiet() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }
};
const Quiet quiet;

H5Object link_props() {
  hid_t p = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(p, 1);
  return H5Object(p, H5Pclose);
}

template <class T>
void write_impl(const H5File& f, const std::string& name, std::span<const T> data, const std::vector<std::size_t>& dims,
                const std::string& unit, hid_t type) {
  std::size_t count = 1;
  std::vector<hsize_t> hd(dims.begin(), dims.end());
  for (auto d : dims) count *= d;
  if (count != data.size()) fail(f.path(), name + ": shape does not match the data");
  H5Object space(H5Screate_simple(static_cast<int>(hd.size()), hd.data(), nullptr), H5Sclose);
  auto lp = link_props();
  H5Object dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  if (count > 4096) {  // chunked + compressed for large arrays
    std::vector<hsize_t> chunk = hd;
    chunk[0] = std::max<hsize_t>(1, std::min<hsize_t>(hd[0], (1u << 16) / std::max<std::size_t>(1, count / hd[0])));
    H5Pset_chunk(dcpl.id(), static_cast<int>(chunk.size()), chunk.data());
    H5Pset_deflate(dcpl.id(), 4);
  }
  H5Object ds(H5Dcreate2(f.id(), name.c_str(), type, space.id(), lp.id(), dcpl.id(), H5P_DEFAULT), H5Dclose);
  if (ds.id() < 0) fail(f.path(), "cannot create dataset " + name);
  if (count > 0 && H5Dwrite(ds.id(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()) < 0)
    fail(f.path(), "cannot write dataset " + name);
  if (!unit.empty()) const_cast<H5File&>(f).attr(name, "unit", unit);
}

template <class T>
std::vector<T> read_impl(const H5File& f, const std::string& name, std::vector<std::size_t>* dims, hid_t type) {
  H5Object ds(H5Dopen2(f.id(), name.c_str(), H5P_DEFAULT), H5Dclose);
  if (ds.id() < 0) fail(f.path(), "no dataset " + name);
  H5Object space(H5Dget_space(ds.id()), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.id());
  std::vector<hsize_t> hd(static_cast<std::size_t>(std::max(rank, 0)));
  H5Sget_simple_extent_dims(space.id(), hd.data(), nullptr);
  std::size_t count = 1;
  for (auto d : hd) count *= d;
  std::vector<T> out(count);
  if (count > 0 && H5Dread(ds.id(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    fail(f.path(), "cannot read dataset " + name);
  if (dims) dims->assign(hd.begin(), hd.end());
  return out;
}

H5Object open_object(const H5File& f, const std::string& object) {
  hid_t o = H5Oopen(f.id(), object.c_str(), H5P_DEFAULT);
  if (o < 0) fail(f.path(), "no object " + object);
  return H5Object(o, H5Oclose);
}

void write_attr(const H5File& f, const std::string& object, const std::string& name, hid_t type, const void* value) {
  auto o = open_object(f, object);
  if (H5Aexists(o.id(), name.c_str()) > 0) H5Adelete(o.id(), name.c_str());
  H5Object space(H5Screate(H5S_SCALAR), H5Sclose);
  H5Object a(H5Acreate2(o.id(), name.c_str(), type, space.id(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (a.id() < 0 || H5Awrite(a.id(), type, value) < 0) fail(f.path(), "cannot write attribute " + object + "@" + name);
}

}  // namespace

H5Object& H5Object::operator=(H5Object&& o) noexcept {
  if (this != &o) {
    if (id_ >= 0 && close_) close_(id_);
    id_ = o.id_;
    close_ = o.close_;
    o.id_ = -1;
  }
  return *this;
}

H5Object::~H5Object() {
  if (id_ >= 0 && close_) close_(id_);
}

H5File H5File::create(const std::string& path) {
  H5File f;
  f.path_ = path;
  f.file_ = H5Object(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
  if (f.file_.id() < 0) fail(path, "cannot create the file");
  return f;
}

H5File H5File::open(const std::string& path) {
  H5File f;
  f.path_ = path;
  f.file_ = H5Object(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (f.file_.id() < 0) fail(path, "cannot open the file (missing, or not HDF5)");
  return f;
}

H5File H5File::open_rw(const std::string& path) {
  H5File f;
  f.path_ = path;
  f.file_ = H5Object(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose);
  if (f.file_.id() < 0) fail(path, "cannot open the file for writing (missing, read-only, or not HDF5)");
  return f;
}

void H5File::remove(const std::string& object) {
  if (!exists(object)) return;
  if (H5Ldelete(id(), object.c_str(), H5P_DEFAULT) < 0) fail(path_, "cannot remove " + object);
}

bool H5File::exists(const std::string& object) const {
  // Check each link along the path, as H5Lexists requires.
  std::size_t pos = 0;
  while (true) {
    pos = object.find('/', pos + 1);
    const std::string prefix = object.substr(0, pos);
    if (!prefix.empty() && prefix != "/" && H5Lexists(id(), prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    if (pos == std::string::npos) return true;
  }
}

void H5File::group(const std::string& path) {
  if (exists(path)) return;
  auto lp = link_props();
  H5Object g(H5Gcreate2(id(), path.c_str(), lp.id(), H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  if (g.id() < 0) fail(path_, "cannot create group " + path);
}

void H5File::write(const std::string& dataset, std::span<const double> data, const std::vector<std::size_t>& dims,
                   const std::string& unit) {
  write_impl(*this, dataset, data, dims, unit, H5T_NATIVE_DOUBLE);
}

void H5File::write(const std::string& dataset, std::span<const std::int64_t> data, const std::vector<std::size_t>& dims,
                   const std::string& unit) {
  write_impl(*this, dataset, data, dims, unit, H5T_NATIVE_INT64);
}

void H5File::create_chunked(const std::string& dataset, const std::vector<std::size_t>& dims,
                            const std::vector<std::size_t>& chunk, const std::string& unit) {
  if (dims.empty() || chunk.size() != dims.size()) fail(path_, dataset + ": chunk rank differs from the shape");
  std::vector<hsize_t> hd(dims.begin(), dims.end()), hc(chunk.begin(), chunk.end());
  for (std::size_t k = 0; k < hc.size(); ++k)
    hc[k] = std::max<hsize_t>(1, std::min(hc[k], std::max<hsize_t>(1, hd[k])));
  H5Object space(H5Screate_simple(static_cast<int>(hd.size()), hd.data(), nullptr), H5Sclose);
  auto lp = link_props();
  H5Object dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  H5Pset_chunk(dcpl.id(), static_cast<int>(hc.size()), hc.data());
  H5Pset_shuffle(dcpl.id());  // byte planes first: doubles deflate better
  H5Pset_deflate(dcpl.id(), 4);
  H5Object ds(H5Dcreate2(id(), dataset.c_str(), H5T_NATIVE_DOUBLE, space.id(), lp.id(), dcpl.id(), H5P_DEFAULT),
              H5Dclose);
  if (ds.id() < 0) fail(path_, "cannot create dataset " + dataset);
  if (!unit.empty()) attr(dataset, "unit", unit);
}

void H5File::write_rows(const std::string& dataset, std::size_t first, const std::vector<double>& data) {
  H5Object ds(H5Dopen2(id(), dataset.c_str(), H5P_DEFAULT), H5Dclose);
  if (ds.id() < 0) fail(path_, "no dataset " + dataset);
  H5Object space(H5Dget_space(ds.id()), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.id());
  std::vector<hsize_t> hd(static_cast<std::size_t>(std::max(rank, 1)));
  H5Sget_simple_extent_dims(space.id(), hd.data(), nullptr);
  hsize_t row = 1;
  for (std::size_t k = 1; k < hd.size(); ++k) row *= hd[k];
  if (row == 0 || data.size() % row != 0) fail(path_, dataset + ": rows of the wrong size");
  std::vector<hsize_t> start(hd.size(), 0), count = hd;
  start[0] = first;
  count[0] = data.size() / row;
  if (count[0] == 0) return;
  if (start[0] + count[0] > hd[0]) fail(path_, dataset + ": rows beyond the dataset");
  H5Sselect_hyperslab(space.id(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
  H5Object memory(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr), H5Sclose);
  if (H5Dwrite(ds.id(), H5T_NATIVE_DOUBLE, memory.id(), space.id(), H5P_DEFAULT, data.data()) < 0)
    fail(path_, "cannot write rows of " + dataset);
}

void H5File::attr(const std::string& object, const std::string& name, const std::string& value) {
  // Variable-length UTF-8, so that h5py reads a str, not bytes.
  H5Object type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.id(), H5T_VARIABLE);
  H5Tset_cset(type.id(), H5T_CSET_UTF8);
  const char* text = value.c_str();
  write_attr(*this, object, name, type.id(), &text);
}

void H5File::attr(const std::string& object, const std::string& name, double value) {
  write_attr(*this, object, name, H5T_NATIVE_DOUBLE, &value);
}

void H5File::attr(const std::string& object, const std::string& name, std::int64_t value) {
  write_attr(*this, object, name, H5T_NATIVE_INT64, &value);
}

std::vector<double> H5File::read_doubles(const std::string& dataset, std::vector<std::size_t>* dims) const {
  return read_impl<double>(*this, dataset, dims, H5T_NATIVE_DOUBLE);
}

std::vector<std::int64_t> H5File::read_ints(const std::string& dataset, std::vector<std::size_t>* dims) const {
  return read_impl<std::int64_t>(*this, dataset, dims, H5T_NATIVE_INT64);
}

std::vector<std::size_t> H5File::shape(const std::string& dataset) const {
  H5Object ds(H5Dopen2(id(), dataset.c_str(), H5P_DEFAULT), H5Dclose);
  if (ds.id() < 0) fail(path_, "no dataset " + dataset);
  H5Object space(H5Dget_space(ds.id()), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.id());
  std::vector<hsize_t> hd(static_cast<std::size_t>(std::max(rank, 0)));
  H5Sget_simple_extent_dims(space.id(), hd.data(), nullptr);
  return std::vector<std::size_t>(hd.begin(), hd.end());
}

std::vector<double> H5File::read_rows(const std::string& dataset, std::size_t first, std::size_t count,
                                      std::vector<std::size_t>* dims) const {
  H5Object ds(H5Dopen2(id(), dataset.c_str(), H5P_DEFAULT), H5Dclose);
  if (ds.id() < 0) fail(path_, "no dataset " + dataset);
  H5Object space(H5Dget_space(ds.id()), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.id());
  if (rank < 1) fail(path_, dataset + ": not an array");
  std::vector<hsize_t> hd(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space.id(), hd.data(), nullptr);
  if (first + count > hd[0]) fail(path_, dataset + ": rows beyond the dataset");
  if (dims) dims->assign(hd.begin(), hd.end());
  std::vector<hsize_t> start(hd.size(), 0), n = hd;
  start[0] = first;
  n[0] = count;
  std::size_t total = 1;
  for (auto v : n) total *= v;
  std::vector<double> out(total);
  if (total == 0) return out;
  H5Sselect_hyperslab(space.id(), H5S_SELECT_SET, start.data(), nullptr, n.data(), nullptr);
  H5Object memory(H5Screate_simple(static_cast<int>(n.size()), n.data(), nullptr), H5Sclose);
  if (H5Dread(ds.id(), H5T_NATIVE_DOUBLE, memory.id(), space.id(), H5P_DEFAULT, out.data()) < 0)
    fail(path_, "cannot read rows of " + dataset);
  return out;
}

std::string H5File::read_string_attr(const std::string& object, const std::string& name) const {
  auto o = open_object(*this, object);
  H5Object a(H5Aopen(o.id(), name.c_str(), H5P_DEFAULT), H5Aclose);
  if (a.id() < 0) fail(path_, "no attribute " + object + "@" + name);
  H5Object type(H5Aget_type(a.id()), H5Tclose);
  if (H5Tis_variable_str(type.id()) > 0) {
    char* text = nullptr;
    if (H5Aread(a.id(), type.id(), &text) < 0) fail(path_, "cannot read attribute " + name);
    std::string out = text ? text : "";
    H5free_memory(text);
    return out;
  }
  const std::size_t size = H5Tget_size(type.id());
  std::string out(size, '\0');
  if (H5Aread(a.id(), type.id(), out.data()) < 0) fail(path_, "cannot read attribute " + name);
  while (!out.empty() && out.back() == '\0') out.pop_back();
  return out;
}

double H5File::read_double_attr(const std::string& object, const std::string& name) const {
  auto o = open_object(*this, object);
  H5Object a(H5Aopen(o.id(), name.c_str(), H5P_DEFAULT), H5Aclose);
  if (a.id() < 0) fail(path_, "no attribute " + object + "@" + name);
  double v = 0;
  if (H5Aread(a.id(), H5T_NATIVE_DOUBLE, &v) < 0) fail(path_, "cannot read attribute " + name);
  return v;
}

std::int64_t H5File::read_int_attr(const std::string& object, const std::string& name) const {
  auto o = open_object(*this, object);
  H5Object a(H5Aopen(o.id(), name.c_str(), H5P_DEFAULT), H5Aclose);
  if (a.id() < 0) fail(path_, "no attribute " + object + "@" + name);
  std::int64_t v = 0;
  if (H5Aread(a.id(), H5T_NATIVE_INT64, &v) < 0) fail(path_, "cannot read attribute " + name);
  return v;
}

bool H5File::has_attr(const std::string& object, const std::string& name) const {
  if (!exists(object)) return false;
  auto o = open_object(*this, object);
  return H5Aexists(o.id(), name.c_str()) > 0;
}

}  // namespace vibrochute
