// checkpoint.h5 through the HDF5 C API (io/checkpoint_file.hpp).
#include "ibdem/io/checkpoint_file.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <type_traits>

#include "ibdem/util/error.hpp"

namespace ibdem {

namespace {

constexpr const char* kFormat = "ibdem checkpoint 3";  // 3: natural shapes, attributes, HDF5 strings
constexpr const char* kFormat2 = "ibdem checkpoint 2";  // ibdem 0.5's first layout: still read
// Arrays of more values than this are verified in pieces and read on demand.
constexpr std::size_t kKeptValues = std::size_t{1} << 16;
static_assert(std::is_same_v<hid_t, std::int64_t>);  // the reader keeps its file as an int64

// FNV-1a, 64 bit.
struct Hash {
  std::uint64_t h = 1469598103934665603ull;
  void add(const void* data, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(data);
    for (std::size_t k = 0; k < n; ++k) h = (h ^ b[k]) * 1099511628211ull;
  }
  void add(const std::string& s) { add(s.data(), s.size()); }
  void add(std::uint64_t x) { add(&x, sizeof x); }
};

// An entry's hash before its values: its name, kind, size and width (an
// array written or verified in pieces adds its values as they come).
Hash entry_hash_begun(const std::string& name, char kind, std::size_t rows, std::size_t width) {
  Hash h;
  h.add(name);
  h.add(static_cast<std::uint64_t>(kind));
  h.add(static_cast<std::uint64_t>(rows));
  h.add(static_cast<std::uint64_t>(width));
  return h;
}

std::uint64_t entry_hash(const std::string& name, char kind, std::size_t rows, std::size_t width, const void* data,
                         std::size_t bytes) {
  Hash h = entry_hash_begun(name, kind, rows, width);
  h.add(data, bytes);
  return h.h;
}

std::string hex(std::uint64_t x) {
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(x));
  return b;
}

// Rows first .. first + n - 1 of a dataset (along its first axis, whole
// along the others) into out, which has room for `room` values; false if
// HDF5 fails or they would not fit.
bool read_rows_of(hid_t ds, hid_t type, hsize_t first, hsize_t n, void* out, hsize_t room) {
  const hid_t space = H5Dget_space(ds);
  const int nd = H5Sget_simple_extent_ndims(space);
  std::vector<hsize_t> dims(std::max(nd, 1), 1), start(dims.size(), 0);
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  start[0] = first;
  dims[0] = n;
  hsize_t values = 1;
  for (hsize_t d : dims) values *= d;
  if (nd < 1 || values > room) {
    H5Sclose(space);
    return false;
  }
  const hid_t mem = H5Screate_simple(1, &values, nullptr);
  const bool ok = H5Sselect_hyperslab(space, H5S_SELECT_SET, start.data(), nullptr, dims.data(), nullptr) >= 0 &&
                  H5Dread(ds, type, mem, space, H5P_DEFAULT, out) >= 0;
  H5Sclose(mem);
  H5Sclose(space);
  return ok;
}

// HDF5 prints its own error stack on every failed call unless told not to.
// Nor may it close files at exit: after a failed write (a full disk, the
// file-size limit) its own clean-up at exit crashed inside H5F__close_cb
// (exit status 139 instead of the run's 1); the system closes them.
void quiet_hdf5() {
  static const bool once = [] {
    H5dont_atexit();  // before any other HDF5 call
    return true;
  }();
  (void)once;
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

}  // namespace

// A fixed-length UTF-8 string type of n bytes (HDF5 allows no empty one).
hid_t string_type(std::size_t n) {
  const hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, std::max<std::size_t>(n, 1));
  H5Tset_strpad(t, H5T_STR_NULLPAD);
  H5Tset_cset(t, H5T_CSET_UTF8);
  return t;
}

struct CheckpointWriter::File {
  std::string path, tmp;
  hid_t id = -1, lcpl = -1;
  bool committed = false;
  std::map<std::string, std::pair<std::string, std::uint64_t>> index;  // name -> ("kind where width count", hash)

  void check(herr_t r, const std::string& what) const {
    if (r < 0) throw RunError(tmp + ": HDF5 could not " + what + os_reason());
  }
  void note(const std::string& name, char kind, char where, std::size_t width, std::size_t count, const void* data,
            std::size_t bytes) {
    noted(name, kind, where, width, count, entry_hash(name, kind, count, width, data, bytes));
  }
  void noted(const std::string& name, char kind, char where, std::size_t width, std::size_t count, std::uint64_t hash) {
    std::ostringstream line;
    line << kind << " " << where << " " << width << " " << count;
    index[name] = {line.str(), hash};
  }
  // An array being written in pieces (begin_rows .. end_rows): its hash
  // grows as entry_hash would over the whole.
  struct Stream {
    hid_t ds = -1, type = -1;
    char kind = 'd';
    std::size_t rows = 0, width = 1, at = 0;
    Hash hash;
  };
  std::map<std::string, Stream> streams;
  Stream& stream(const std::string& name) {
    auto it = streams.find(name);
    if (it == streams.end()) throw RunError(tmp + ": checkpoint entry " + name + " written in pieces without begin_rows (a bug)");
    return it->second;
  }
  template <typename T>
  void piece(const std::string& name, const T* v, std::size_t rows, char kind) {
    auto& st = stream(name);
    if (st.kind != kind) throw RunError(tmp + ": checkpoint entry " + name + " given values of another kind (a bug)");
    if (st.at + rows > st.rows) throw RunError(tmp + ": checkpoint entry " + name + " given more rows than begun (a bug)");
    if (rows == 0) return;
    const hid_t space = H5Dget_space(st.ds);
    const hsize_t start[2] = {st.at, 0}, count[2] = {rows, st.width};
    herr_t r = H5Sselect_hyperslab(space, H5S_SELECT_SET, start, nullptr, count, nullptr);
    const hsize_t n = rows * st.width;
    const hid_t mem = H5Screate_simple(1, &n, nullptr);
    if (r >= 0) r = H5Dwrite(st.ds, st.type, mem, space, H5P_DEFAULT, v);
    H5Sclose(mem);
    H5Sclose(space);
    check(r, "write " + name);
    st.hash.add(v, n * sizeof(T));
    st.at += rows;
  }
  // Large arrays: chunked (about 64k values), shuffled, deflated.
  static hid_t creation(const std::vector<hsize_t>& dims, std::size_t count) {
    const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    if (!dims.empty() && count > 4096) {
      std::vector<hsize_t> chunk = dims;
      hsize_t rest = 1;
      for (std::size_t k = 1; k < dims.size(); ++k) rest *= dims[k];
      chunk[0] = std::min<hsize_t>(dims[0], std::max<hsize_t>(1, 65536 / std::max<hsize_t>(rest, 1)));
      H5Pset_chunk(dcpl, int(chunk.size()), chunk.data());
      H5Pset_shuffle(dcpl);
      H5Pset_deflate(dcpl, 1);
    }
    return dcpl;
  }
  void fresh(const std::string& name) const {
    if (index.count(name)) throw RunError(tmp + ": checkpoint entry " + name + " written twice");
  }
  // A dataset of `dims` (slowest first; none: a single value) and its attributes.
  void dataset(const std::string& name, hid_t type, const void* data, const std::vector<hsize_t>& dims,
               std::size_t width, std::size_t elem_bytes, char kind, const StateWriter::GridShape* grid = nullptr,
               std::size_t count_override = SIZE_MAX) {
    fresh(name);
    std::size_t count = 1;
    for (hsize_t d : dims) count *= d;
    const hid_t space = dims.empty() ? H5Screate(H5S_SCALAR) : H5Screate_simple(int(dims.size()), dims.data(), nullptr);
    const hid_t dcpl = creation(dims, count);
    const hid_t ds = H5Dcreate2(id, name.c_str(), type, space, lcpl, dcpl, H5P_DEFAULT);
    herr_t r = ds < 0 ? -1 : 0;
    if (ds >= 0 && count > 0) r = H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
    if (ds >= 0 && r >= 0 && grid) r = grid_attributes(ds, *grid);
    if (ds >= 0) H5Dclose(ds);
    H5Pclose(dcpl);
    H5Sclose(space);
    check(r, "write " + name);
    if (count_override != SIZE_MAX) count = count_override;
    note(name, kind, 'D', width, count, data, count * elem_bytes);
  }
  // ghost_layers, interior_cells (slowest axis first, as the dataset), axes, location.
  herr_t grid_attributes(hid_t ds, const StateWriter::GridShape& g) const {
    std::vector<std::int64_t> inner;
    for (std::size_t k = g.dims.size(); k-- > 0;)
      inner.push_back(static_cast<std::int64_t>(g.dims[k]) - 2 * g.ghost);
    const std::string axes = g.dims.size() == 3 ? "z y x" : g.dims.size() == 2 ? "y x" : "x";
    herr_t r = attribute(ds, "ghost_layers", H5T_NATIVE_INT64, std::vector<std::int64_t>{g.ghost}.data(), 1);
    if (r >= 0) r = attribute(ds, "interior_cells", H5T_NATIVE_INT64, inner.data(), inner.size());
    if (r >= 0) r = text_attribute(ds, "axes", axes);
    if (r >= 0) r = text_attribute(ds, "location", g.location);
    return r;
  }
  static herr_t attribute(hid_t obj, const std::string& name, hid_t type, const void* data, std::size_t n) {
    const hsize_t dims[1] = {n};
    const hid_t space = n == 1 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, dims, nullptr);
    const hid_t at = H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT);
    herr_t r = at < 0 ? -1 : H5Awrite(at, type, data);
    if (at >= 0) H5Aclose(at);
    H5Sclose(space);
    return r;
  }
  static herr_t text_attribute(hid_t obj, const std::string& name, const std::string& s) {
    const hid_t t = string_type(s.size());
    std::string padded = s;
    padded.resize(std::max<std::size_t>(s.size(), 1), '\0');
    const herr_t r = attribute(obj, name, t, padded.data(), 1);
    H5Tclose(t);
    return r;
  }
  // A single value: an attribute of its group ("run/time": attribute time of run).
  void single(const std::string& name, hid_t type, const void* data, std::size_t bytes, char kind) {
    fresh(name);
    const auto cut = name.rfind('/');
    const std::string group = cut == std::string::npos ? "/" : name.substr(0, cut);
    const std::string leaf = cut == std::string::npos ? name : name.substr(cut + 1);
    hid_t g = H5Lexists(id, group.c_str(), H5P_DEFAULT) > 0 || group == "/"
                  ? H5Gopen2(id, group.c_str(), H5P_DEFAULT)
                  : H5Gcreate2(id, group.c_str(), lcpl, H5P_DEFAULT, H5P_DEFAULT);
    herr_t r = g < 0 ? -1 : attribute(g, leaf, type, data, 1);
    if (g >= 0) H5Gclose(g);
    check(r, "write " + name);
    note(name, kind, 'A', 1, 1, data, bytes);
  }
  void text(const std::string& name, const std::string& s) {
    const hid_t type = string_type(s.size());
    std::string padded = s;
    padded.resize(std::max<std::size_t>(s.size(), 1), '\0');
    dataset(name, type, padded.data(), {}, 1, 1, 't', nullptr, s.size());
    H5Tclose(type);
  }
};

CheckpointWriter::CheckpointWriter(std::string path) : f_(std::make_unique<File>()) {
  quiet_hdf5();
  f_->path = std::move(path);
  f_->tmp = f_->path + ".tmp";
  f_->id = H5Fcreate(f_->tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (f_->id < 0) throw RunError(f_->tmp + ": cannot create the checkpoint file");
  f_->lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(f_->lcpl, 1);
}

CheckpointWriter::~CheckpointWriter() {
  for (auto& [name, st] : f_->streams)
    if (st.ds >= 0) H5Dclose(st.ds);
  if (f_->lcpl >= 0) H5Pclose(f_->lcpl);
  if (f_->id >= 0) H5Fclose(f_->id);
  if (!f_->committed) {
    std::error_code ec;
    std::filesystem::remove(f_->tmp, ec);
  }
}

namespace {
std::vector<hsize_t> rows_by(std::size_t size, std::size_t width) {
  const std::size_t rows = width ? size / width : 0;
  return width > 1 ? std::vector<hsize_t>{rows, width} : std::vector<hsize_t>{rows};
}
}  // namespace

void CheckpointWriter::write(const std::string& name, const std::vector<double>& v, std::size_t width) {
  f_->dataset(name, H5T_NATIVE_DOUBLE, v.data(), rows_by(v.size(), width), width, sizeof(double), 'd');
}

void CheckpointWriter::write(const std::string& name, const std::vector<std::int64_t>& v, std::size_t width) {
  f_->dataset(name, H5T_NATIVE_INT64, v.data(), rows_by(v.size(), width), width, sizeof(std::int64_t), 'i');
}

void CheckpointWriter::write_text(const std::string& name, const std::string& text) { f_->text(name, text); }

void CheckpointWriter::scalar(const std::string& name, double x) {
  f_->single(name, H5T_NATIVE_DOUBLE, &x, sizeof x, 'd');
}

void CheckpointWriter::integer(const std::string& name, std::int64_t x) {
  f_->single(name, H5T_NATIVE_INT64, &x, sizeof x, 'i');
}

void CheckpointWriter::grid(const std::string& name, const std::vector<double>& v, const GridShape& shape) {
  std::vector<hsize_t> dims;  // slowest axis first, as C and numpy index
  std::size_t n = 1;
  for (std::size_t k = shape.dims.size(); k-- > 0;) {
    dims.push_back(shape.dims[k]);
    n *= shape.dims[k];
  }
  if (n != v.size()) throw RunError(f_->tmp + ": " + name + " does not fill its grid");
  f_->dataset(name, H5T_NATIVE_DOUBLE, v.data(), dims, 1, sizeof(double), 'd', &shape);
}

void CheckpointWriter::begin_rows(const std::string& name, char kind, std::size_t rows, std::size_t width) {
  File& f = *f_;
  f.fresh(name);
  if (f.streams.count(name)) throw RunError(f.tmp + ": checkpoint entry " + name + " begun twice (a bug)");
  if ((kind != 'd' && kind != 'i') || width == 0) throw RunError(f.tmp + ": checkpoint entry " + name + ": bad kind or width (a bug)");
  File::Stream st;
  st.kind = kind;
  st.type = kind == 'd' ? H5T_NATIVE_DOUBLE : H5T_NATIVE_INT64;
  st.rows = rows;
  st.width = width;
  st.hash = entry_hash_begun(name, kind, rows * width, width);  // as entry_hash, the values to come
  const std::vector<hsize_t> dims = width > 1 ? std::vector<hsize_t>{rows, width} : std::vector<hsize_t>{rows};
  const hid_t space = H5Screate_simple(int(dims.size()), dims.data(), nullptr);
  const hid_t dcpl = File::creation(dims, rows * width);
  // A piece rarely ends on a chunk's edge: room for the chunk it leaves half written.
  const hid_t dapl = H5Pcreate(H5P_DATASET_ACCESS);
  H5Pset_chunk_cache(dapl, 1031, std::size_t{4} << 20, 1.0);
  st.ds = H5Dcreate2(f.id, name.c_str(), st.type, space, f.lcpl, dcpl, dapl);
  H5Pclose(dapl);
  H5Pclose(dcpl);
  H5Sclose(space);
  f.check(st.ds < 0 ? -1 : 0, "create " + name);
  f.streams.emplace(name, st);
}


void CheckpointWriter::put_rows(const std::string& name, const double* v, std::size_t rows) {
  f_->piece(name, v, rows, 'd');
}

void CheckpointWriter::put_rows(const std::string& name, const std::int64_t* v, std::size_t rows) {
  f_->piece(name, v, rows, 'i');
}

void CheckpointWriter::end_rows(const std::string& name) {
  File& f = *f_;
  auto& st = f.stream(name);
  if (st.at != st.rows)
    throw RunError(f.tmp + ": checkpoint entry " + name + " ended after " + std::to_string(st.at) + " of " +
                   std::to_string(st.rows) + " rows (a bug)");
  const herr_t r = H5Dclose(st.ds);
  st.ds = -1;
  f.check(r, "write " + name);
  f.noted(name, st.kind, 'D', st.width, st.rows * st.width, st.hash.h);
  f.streams.erase(name);
}

void CheckpointWriter::commit() {
  if (!f_->streams.empty()) throw RunError(f_->tmp + ": checkpoint entry " + f_->streams.begin()->first + " not ended (a bug)");
  Hash all;
  std::ostringstream idx;
  for (const auto& [name, e] : f_->index) {
    idx << e.first << " " << name << "\n";
    all.add(e.second);
  }
  const std::string index = idx.str();
  const hid_t root = H5Gopen2(f_->id, "/", H5P_DEFAULT);
  herr_t r = root < 0 ? -1 : 0;
  for (const auto& [key, value] : {std::pair<const char*, std::string>{"_format", kFormat}, {"_index", index},
                                   {"_checksum", hex(all.h)}})
    if (r >= 0) r = File::text_attribute(root, key, value);
  if (root >= 0) H5Gclose(root);
  f_->check(r, "write the index");
  if (H5Fflush(f_->id, H5F_SCOPE_GLOBAL) < 0 || H5Fclose(f_->id) < 0) {
    f_->id = -1;
    throw RunError(f_->tmp + ": HDF5 could not close the checkpoint file" + os_reason());
  }
  f_->id = -1;
  std::error_code ec;
  std::filesystem::rename(f_->tmp, f_->path, ec);  // atomic on one file system
  if (ec) throw RunError(f_->path + ": cannot replace the checkpoint (" + ec.message() + ")");
  f_->committed = true;
}

// ---- reading -----------------------------------------------------------------

namespace {

// A string attribute of obj, or false.
bool read_text_attribute(hid_t obj, const char* name, std::string& out) {
  if (H5Aexists(obj, name) <= 0) return false;
  const hid_t at = H5Aopen(obj, name, H5P_DEFAULT);
  if (at < 0) return false;
  const hid_t ft = H5Aget_type(at);
  const std::size_t n = H5Tget_class(ft) == H5T_STRING ? H5Tget_size(ft) : 0;
  H5Tclose(ft);
  std::vector<char> b(n);
  const hid_t mt = string_type(n);
  const bool ok = n > 0 && H5Aread(at, mt, b.data()) >= 0;
  H5Tclose(mt);
  H5Aclose(at);
  if (!ok) return false;
  out.assign(b.begin(), std::find(b.begin(), b.end(), '\0'));
  return true;
}

}  // namespace

CheckpointReader::CheckpointReader(std::string path) : path_(std::move(path)) {
  quiet_hdf5();
  if (!std::filesystem::exists(path_))
    throw InputError(path_ + ": no checkpoint here (a run writes it every [output] checkpoint_interval and when "
                     "it stops)");
  if (H5Fis_hdf5(path_.c_str()) <= 0)
    throw InputError(path_ + ": not a readable HDF5 file (truncated or corrupt); no state can be resumed from it");
  const hid_t file = H5Fopen(path_.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0) throw InputError(path_ + ": HDF5 cannot open it (truncated or corrupt); no state can be resumed from it");
  // Format 2 (and 1): rows x width datasets only, text as byte arrays.
  const hid_t byte_text = H5Tcopy(H5T_C_S1);
  H5Tset_size(byte_text, 1);
  auto load2 = [&](const std::string& name, hid_t type, std::size_t elem, std::size_t& rows, std::size_t& width,
                   std::vector<char>& bytes) {
    const hid_t ds = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
    if (ds < 0) return false;
    const hid_t space = H5Dget_space(ds);
    hsize_t dims[2] = {0, 0};
    const int nd = H5Sget_simple_extent_dims(space, dims, nullptr);
    H5Sclose(space);
    rows = dims[0];
    width = nd == 2 ? dims[1] : 1;
    bytes.assign(rows * width * elem, 0);
    const herr_t r = nd == 2 && rows * width > 0 ? H5Dread(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data()) : 0;
    H5Dclose(ds);
    return nd == 2 && r >= 0;
  };
  // Format 3: a dataset of `count` values (text: `count` bytes of a string), or an attribute.
  // A large dataset (more than kKeptValues values) is fed to `hash` piece
  // by piece instead (when given) and left in the file: bytes stays empty.
  auto load3 = [&](const std::string& name, char kind, char where, std::size_t count, std::vector<char>& bytes,
                   Hash* hash) {
    const hid_t num = kind == 'd' ? H5T_NATIVE_DOUBLE : H5T_NATIVE_INT64;
    if (where == 'A') {
      const auto cut = name.rfind('/');
      const std::string group = cut == std::string::npos ? "/" : name.substr(0, cut);
      const std::string leaf = cut == std::string::npos ? name : name.substr(cut + 1);
      if (kind == 't' || count != 1 || H5Aexists_by_name(file, group.c_str(), leaf.c_str(), H5P_DEFAULT) <= 0)
        return false;
      const hid_t at = H5Aopen_by_name(file, group.c_str(), leaf.c_str(), H5P_DEFAULT, H5P_DEFAULT);
      if (at < 0) return false;
      const hid_t space = H5Aget_space(at);
      const bool one = H5Sget_simple_extent_npoints(space) == 1;
      H5Sclose(space);
      bytes.assign(8, 0);
      const bool ok = one && H5Aread(at, num, bytes.data()) >= 0;
      H5Aclose(at);
      return ok;
    }
    if (H5Lexists(file, name.c_str(), H5P_DEFAULT) <= 0) return false;
    const hid_t ds = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
    if (ds < 0) return false;
    const hid_t space = H5Dget_space(ds);
    const auto points = static_cast<std::size_t>(std::max<hssize_t>(H5Sget_simple_extent_npoints(space), 0));
    H5Sclose(space);
    bool ok = false;
    if (kind == 't') {
      const hid_t ft = H5Dget_type(ds);
      const std::size_t size = H5Tget_class(ft) == H5T_STRING ? H5Tget_size(ft) : 0;
      H5Tclose(ft);
      if (points == 1 && size >= std::max<std::size_t>(count, 1)) {
        const hid_t mt = string_type(size);
        bytes.assign(size, 0);
        ok = H5Dread(ds, mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data()) >= 0;
        bytes.resize(count);
        H5Tclose(mt);
      }
    } else if (points == count && count > kKeptValues && hash) {
      // Large: hashed in pieces of whole rows (the first axis), not kept.
      const hid_t space = H5Dget_space(ds);
      hsize_t rows = 0;
      if (H5Sget_simple_extent_ndims(space) >= 1) {
        std::vector<hsize_t> dims(H5Sget_simple_extent_ndims(space));
        H5Sget_simple_extent_dims(space, dims.data(), nullptr);
        rows = dims[0];
      }
      H5Sclose(space);
      const std::size_t per_row = count / std::max<hsize_t>(rows, 1);
      const hsize_t rows_per = std::max<std::size_t>(1, kKeptValues / std::max<std::size_t>(per_row, 1));
      std::vector<char> piece;
      ok = rows > 0;
      for (hsize_t r0 = 0; ok && r0 < rows; r0 += rows_per) {
        const hsize_t n = std::min(rows_per, rows - r0);
        piece.resize(n * per_row * 8);
        ok = read_rows_of(ds, num, r0, n, piece.data(), n * per_row);
        if (ok) hash->add(piece.data(), piece.size());
      }
      bytes.clear();
    } else if (points == count) {
      bytes.assign(count * 8, 0);
      ok = count == 0 || H5Dread(ds, num, H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data()) >= 0;
    }
    H5Dclose(ds);
    return ok;
  };
  auto text2 = [&](const std::string& name, std::string& out) {
    std::size_t rows = 0, width = 0;
    std::vector<char> b;
    if (!load2(name, byte_text, 1, rows, width, b)) return false;
    out.assign(b.begin(), b.end());
    return true;
  };
  std::string index, checksum;
  const hid_t root = H5Gopen2(file, "/", H5P_DEFAULT);
  const bool v3 = read_text_attribute(root, "_format", format_);
  if (!v3) text2("_format", format_);
  bool ok = format_ == kFormat || format_ == kFormat2;
  std::string why = ok ? "" : "not an ibdem checkpoint this version reads (format \"" + format_ + "\", expected \"" +
                                  kFormat + "\" or \"" + kFormat2 + "\")";
  if (ok && !(v3 ? read_text_attribute(root, "_index", index) && read_text_attribute(root, "_checksum", checksum)
                 : text2("_index", index) && text2("_checksum", checksum))) {
    ok = false;
    why = "incomplete (no index or checksum)";
  }
  H5Gclose(root);
  Hash all;
  std::istringstream in(index);
  std::string line;
  while (ok && std::getline(in, line)) {
    std::istringstream ls(line);
    char kind = 0, where = 'D';
    std::size_t width = 0, count = 0, rows = 0;
    std::string name;
    if (v3)
      ls >> kind >> where >> width >> count >> name;
    else
      ls >> kind >> rows >> width >> name;
    Entry e;
    e.kind = kind;
    std::vector<char> b;
    bool read = false;
    Hash piece_hash = entry_hash_begun(name, kind, count, width);  // a large dataset's, read in pieces
    const bool large = v3 && where == 'D' && (kind == 'd' || kind == 'i') && count > kKeptValues;
    if (v3) {
      read = (kind == 'd' || kind == 'i' || kind == 't') && load3(name, kind, where, count, b, large ? &piece_hash : nullptr);
    } else {
      std::size_t r = 0, w = 0;
      read = (kind == 'd'   ? load2(name, H5T_NATIVE_DOUBLE, 8, r, w, b)
              : kind == 'i' ? load2(name, H5T_NATIVE_INT64, 8, r, w, b)
                            : load2(name, byte_text, 1, r, w, b)) &&
             r == rows && w == width;
      count = rows * width;
    }
    if (!read || (kind != 't' && width == 0)) {
      ok = false;
      why = "entry " + name + " is missing or unreadable (truncated or corrupt file)";
      break;
    }
    // Format 2 hashed rows and width, 3 the count and width.
    all.add(large ? piece_hash.h
            : v3  ? entry_hash(name, kind, count, width, b.data(), b.size())
                  : entry_hash(name, kind, rows, width, b.data(), b.size()));
    e.width = width;
    if (large) {
      e.lazy = count;
    } else if (kind == 'd') {
      e.d.resize(count);
      std::memcpy(e.d.data(), b.data(), b.size());
    } else if (kind == 'i') {
      e.i.resize(count);
      std::memcpy(e.i.data(), b.data(), b.size());
    } else {
      e.text.assign(b.begin(), b.end());
    }
    entries_[name] = std::move(e);
  }
  H5Tclose(byte_text);
  if (ok && hex(all.h) != checksum) {
    ok = false;
    why = "checksum mismatch (stored " + checksum + ", computed " + hex(all.h) + "): the file was altered or damaged";
  }
  if (!ok) {
    H5Fclose(file);
    throw InputError(path_ + ": " + why + "; no state can be resumed from it");
  }
  file_ = file;  // the lazy entries are read from it
}

CheckpointReader::~CheckpointReader() {
  if (file_ >= 0) H5Fclose(file_);
}

template <typename T>
std::vector<T> CheckpointReader::from_file(const std::string& name, const Entry& e) const {
  std::vector<T> v(e.lazy);
  const hid_t ds = H5Dopen2(file_, name.c_str(), H5P_DEFAULT);
  const hid_t type = std::is_same_v<T, double> ? H5T_NATIVE_DOUBLE : H5T_NATIVE_INT64;
  const bool ok = ds >= 0 && H5Dread(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) >= 0;
  if (ds >= 0) H5Dclose(ds);
  // Verified when the reader opened the file: a read that fails now is the file changing under the run.
  if (!ok) fail("entry " + name + " could not be read again (the file changed or was removed while resuming)");
  return v;
}

void CheckpointReader::fail(const std::string& what) const { throw InputError(path_ + ": " + what); }

const CheckpointReader::Entry& CheckpointReader::entry(const std::string& name, char kind) const {
  const auto it = entries_.find(name);
  if (it == entries_.end()) fail("no entry " + name + " (a checkpoint of another kind of scene?)");
  if (it->second.kind != kind) fail("entry " + name + " has another type than expected");
  return it->second;
}

std::vector<std::string> CheckpointReader::names() const {
  std::vector<std::string> n;
  for (const auto& [name, e] : entries_) n.push_back(name);
  return n;
}

std::string CheckpointReader::bytes(const std::string& name) const {
  const auto it = entries_.find(name);
  if (it == entries_.end()) fail("no entry " + name);
  const Entry& e = it->second;
  std::string b(1, e.kind);
  b += std::to_string(e.width);
  b += ':';
  const std::vector<double> d = e.lazy && e.kind == 'd' ? from_file<double>(name, e) : std::vector<double>{};
  const std::vector<std::int64_t> i = e.lazy && e.kind == 'i' ? from_file<std::int64_t>(name, e) : std::vector<std::int64_t>{};
  const auto& dd = e.lazy ? d : e.d;
  const auto& ii = e.lazy ? i : e.i;
  b.append(reinterpret_cast<const char*>(dd.data()), dd.size() * sizeof(double));
  b.append(reinterpret_cast<const char*>(ii.data()), ii.size() * sizeof(std::int64_t));
  return b + e.text;
}

bool CheckpointReader::has(const std::string& name) const { return entries_.count(name) > 0; }

std::vector<double> CheckpointReader::read_doubles(const std::string& name, std::size_t width) const {
  const Entry& e = entry(name, 'd');
  if (e.width != width)
    fail("entry " + name + " has rows of " + std::to_string(e.width) + " values, expected " + std::to_string(width) +
         " (a checkpoint of a scene with other dimensions?)");
  return e.lazy ? from_file<double>(name, e) : e.d;
}

std::vector<std::int64_t> CheckpointReader::read_integers(const std::string& name) const {
  const Entry& e = entry(name, 'i');
  return e.lazy ? from_file<std::int64_t>(name, e) : e.i;
}

std::string CheckpointReader::read_text(const std::string& name) const { return entry(name, 't').text; }

std::size_t CheckpointReader::rows(const std::string& name) const {
  const auto it = entries_.find(name);
  if (it == entries_.end()) fail("no entry " + name + " (a checkpoint of another kind of scene?)");
  const Entry& e = it->second;
  const std::size_t values = e.lazy ? e.lazy : e.kind == 'd' ? e.d.size() : e.i.size();
  return values / std::max<std::size_t>(e.width, 1);
}

template <typename T>
std::vector<T> CheckpointReader::rows_of(const std::string& name, char kind, std::size_t width, std::size_t first,
                                         std::size_t n) const {
  const Entry& e = entry(name, kind);
  if (e.width != width)
    fail("entry " + name + " has rows of " + std::to_string(e.width) + " values, expected " + std::to_string(width));
  if (first + n > rows(name))
    fail("entry " + name + " has " + std::to_string(rows(name)) + " rows, fewer than " + std::to_string(first + n));
  std::vector<T> v(n * width);
  if (!e.lazy) {
    const std::vector<T>& all = [&]() -> const std::vector<T>& {
      if constexpr (std::is_same_v<T, double>) return e.d;
      else return e.i;
    }();
    std::copy(all.begin() + first * width, all.begin() + (first + n) * width, v.begin());
    return v;
  }
  if (n == 0) return v;
  const hid_t ds = H5Dopen2(file_, name.c_str(), H5P_DEFAULT);
  const bool ok = ds >= 0 && read_rows_of(ds, std::is_same_v<T, double> ? H5T_NATIVE_DOUBLE : H5T_NATIVE_INT64, first,
                                          n, v.data(), v.size());
  if (ds >= 0) H5Dclose(ds);
  if (!ok) fail("entry " + name + " could not be read again (the file changed or was removed while resuming)");
  return v;
}

std::vector<double> CheckpointReader::read_double_rows(const std::string& name, std::size_t width, std::size_t first,
                                                       std::size_t n) const {
  return rows_of<double>(name, 'd', width, first, n);
}

std::vector<std::int64_t> CheckpointReader::read_integer_rows(const std::string& name, std::size_t width,
                                                              std::size_t first, std::size_t n) const {
  return rows_of<std::int64_t>(name, 'i', width, first, n);
}

}  // namespace ibdem
