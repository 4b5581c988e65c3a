#pragma once
// A thin RAII layer over the HDF5 C API: files, groups, datasets of doubles and integers with their
// units, string and number attributes. Every failure throws with the file and object path.
#include <hdf5.h>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace vibrochute {

class H5Object {
 public:
  H5Object() = default;
  explicit H5Object(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  H5Object(const H5Object&) = delete;
  H5Object& operator=(const H5Object&) = delete;
  H5Object(H5Object&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  H5Object& operator=(H5Object&& o) noexcept;
  ~H5Object();
  hid_t id() const { return id_; }

 private:
  hid_t id_ = -1;
  herr_t (*close_)(hid_t) = nullptr;
};

class H5File {
 public:
  static H5File create(const std::string& path);   // truncates
  static H5File open(const std::string& path);     // read-only
  static H5File open_rw(const std::string& path);  // read-write, the file must exist
  const std::string& path() const { return path_; }
  hid_t id() const { return file_.id(); }

  bool exists(const std::string& object) const;
  void write(const std::string& dataset, std::span<const double> data, const std::vector<std::size_t>& dims,
             const std::string& unit = "");
  void write(const std::string& dataset, std::span<const std::int64_t> data, const std::vector<std::size_t>& dims,
             const std::string& unit = "");
  // A dataset of doubles written in slabs along its first dimension (frames): chunked by `chunk`,
  // shuffled and deflated. write_rows writes rows [first, first + data.size() / row size).
  void create_chunked(const std::string& dataset, const std::vector<std::size_t>& dims,
                      const std::vector<std::size_t>& chunk, const std::string& unit = "");
  void write_rows(const std::string& dataset, std::size_t first, const std::vector<double>& data);
  void attr(const std::string& object, const std::string& name, const std::string& value);
  void attr(const std::string& object, const std::string& name, double value);
  void attr(const std::string& object, const std::string& name, std::int64_t value);
  void group(const std::string& path);
  // Unlinks an object (a group with everything under it); nothing happens when it does not exist.
  void remove(const std::string& object);

  std::vector<double> read_doubles(const std::string& dataset, std::vector<std::size_t>* dims = nullptr) const;
  std::vector<std::int64_t> read_ints(const std::string& dataset, std::vector<std::size_t>* dims = nullptr) const;
  // Rows [first, first + count) of a dataset along its first dimension; `dims` gets the whole shape.
  std::vector<double> read_rows(const std::string& dataset, std::size_t first, std::size_t count,
                                std::vector<std::size_t>* dims = nullptr) const;
  std::vector<std::size_t> shape(const std::string& dataset) const;
  std::string read_string_attr(const std::string& object, const std::string& name) const;
  double read_double_attr(const std::string& object, const std::string& name) const;
  std::int64_t read_int_attr(const std::string& object, const std::string& name) const;
  bool has_attr(const std::string& object, const std::string& name) const;

 private:
  std::string path_;
  H5Object file_;
};

}  // namespace vibrochute
