// checkpoint.h5 through the HDF5 C API (io/checkpoint_file.hpp).
#include "ibdem/io/checkpoint_file.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "ibdem/util/error.hpp"

namespace ibdem {

namespace {

constexpr const char* kFormat = "ibdem checkpoint 2";  // 2: ibdem 0.5 (output/, dem/contacts/)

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

std::uint64_t entry_hash(const std::string& name, char kind, std::size_t rows, std::size_t width, const void* data,
                         std::size_t bytes) {
  Hash h;
  h.add(name);
  h.add(static_cast<std::uint64_t>(kind));
  h.add(static_cast<std::uint64_t>(rows));
  h.add(static_cast<std::uint64_t>(width));
  h.add(data, bytes);
  return h.h;
}

std::string hex(std::uint64_t x) {
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(x));
  return b;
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

struct CheckpointWriter::File {
  std::string path, tmp;
  hid_t id = -1, lcpl = -1;
  bool committed = false;
  std::map<std::string, std::pair<std::string, std::uint64_t>> index;  // name -> ("kind rows width", hash)

  void check(herr_t r, const std::string& what) const {
    if (r < 0) throw RunError(tmp + ": HDF5 could not " + what + os_reason());
  }
  void dataset(const std::string& name, hid_t type, const void* data, std::size_t rows, std::size_t width,
               std::size_t elem_bytes, char kind) {
    if (index.count(name)) throw RunError(tmp + ": checkpoint entry " + name + " written twice");
    hsize_t dims[2] = {rows, width};
    const hid_t space = H5Screate_simple(2, dims, nullptr);
    const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    if (rows * width > 4096) {  // large arrays: chunked, shuffled, deflated
      hsize_t chunk[2] = {std::min<hsize_t>(rows, std::max<hsize_t>(1, 65536 / width)), width};
      H5Pset_chunk(dcpl, 2, chunk);
      H5Pset_shuffle(dcpl);
      H5Pset_deflate(dcpl, 1);
    }
    const hid_t ds = H5Dcreate2(id, name.c_str(), type, space, lcpl, dcpl, H5P_DEFAULT);
    herr_t r = ds < 0 ? -1 : 0;
    if (ds >= 0 && rows * width > 0) r = H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
    if (ds >= 0) H5Dclose(ds);
    H5Pclose(dcpl);
    H5Sclose(space);
    check(r, "write " + name);
    std::ostringstream shape;
    shape << kind << " " << rows << " " << width;
    index[name] = {shape.str(), entry_hash(name, kind, rows, width, data, rows * width * elem_bytes)};
  }
  void text(const std::string& name, const std::string& s) {
    // Stored as a one-dimensional byte array (rows = bytes) with the text type.
    const hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, 1);
    dataset(name, type, s.data(), s.size(), 1, 1, 't');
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
  if (f_->lcpl >= 0) H5Pclose(f_->lcpl);
  if (f_->id >= 0) H5Fclose(f_->id);
  if (!f_->committed) {
    std::error_code ec;
    std::filesystem::remove(f_->tmp, ec);
  }
}

void CheckpointWriter::write(const std::string& name, const std::vector<double>& v, std::size_t width) {
  f_->dataset(name, H5T_NATIVE_DOUBLE, v.data(), width ? v.size() / width : 0, width, sizeof(double), 'd');
}

void CheckpointWriter::write(const std::string& name, const std::vector<std::int64_t>& v, std::size_t width) {
  f_->dataset(name, H5T_NATIVE_INT64, v.data(), width ? v.size() / width : 0, width, sizeof(std::int64_t), 'i');
}

void CheckpointWriter::write_text(const std::string& name, const std::string& text) { f_->text(name, text); }

void CheckpointWriter::commit() {
  Hash all;
  std::ostringstream idx;
  for (const auto& [name, e] : f_->index) {
    idx << e.first << " " << name << "\n";
    all.add(e.second);
  }
  const std::string index = idx.str();
  f_->text("_format", kFormat);
  f_->text("_index", index);
  f_->text("_checksum", hex(all.h));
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

CheckpointReader::CheckpointReader(std::string path) : path_(std::move(path)) {
  quiet_hdf5();
  if (!std::filesystem::exists(path_))
    throw InputError(path_ + ": no checkpoint here (a run writes it every [output] checkpoint_interval and when "
                     "it stops)");
  if (H5Fis_hdf5(path_.c_str()) <= 0)
    throw InputError(path_ + ": not a readable HDF5 file (truncated or corrupt); no state can be resumed from it");
  const hid_t file = H5Fopen(path_.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0) throw InputError(path_ + ": HDF5 cannot open it (truncated or corrupt); no state can be resumed from it");
  // Reads one dataset whole: rows x width elements of `type`.
  auto load = [&](const std::string& name, hid_t type, std::size_t elem, std::size_t& rows, std::size_t& width,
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
    const herr_t r = rows * width > 0 ? H5Dread(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data()) : 0;
    H5Dclose(ds);
    return nd == 2 && r >= 0;
  };
  const hid_t text_type = H5Tcopy(H5T_C_S1);
  H5Tset_size(text_type, 1);
  auto text = [&](const std::string& name, std::string& out) {
    std::size_t rows = 0, width = 0;
    std::vector<char> b;
    if (!load(name, text_type, 1, rows, width, b)) return false;
    out.assign(b.begin(), b.end());
    return true;
  };
  std::string format, index, checksum;
  bool ok = text("_format", format) && format == kFormat;
  std::string why = ok ? "" : "not an ibdem checkpoint of this version (format \"" + format + "\", expected \"" +
                                  kFormat + "\")";
  if (ok && !(text("_index", index) && text("_checksum", checksum))) {
    ok = false;
    why = "incomplete (no index or checksum)";
  }
  Hash all;
  std::istringstream in(index);
  std::string line;
  while (ok && std::getline(in, line)) {
    std::istringstream ls(line);
    char kind = 0;
    std::size_t rows = 0, width = 0;
    std::string name;
    ls >> kind >> rows >> width >> name;
    Entry e;
    e.kind = kind;
    std::vector<char> b;
    std::size_t r = 0, w = 0;
    const bool read = kind == 'd'   ? load(name, H5T_NATIVE_DOUBLE, 8, r, w, b)
                      : kind == 'i' ? load(name, H5T_NATIVE_INT64, 8, r, w, b)
                                    : load(name, text_type, 1, r, w, b);
    if (!read || r != rows || w != width) {
      ok = false;
      why = "entry " + name + " is missing or unreadable (truncated or corrupt file)";
      break;
    }
    all.add(entry_hash(name, kind, rows, width, b.data(), b.size()));
    e.width = width;
    if (kind == 'd') {
      e.d.resize(rows * width);
      std::memcpy(e.d.data(), b.data(), b.size());
    } else if (kind == 'i') {
      e.i.resize(rows * width);
      std::memcpy(e.i.data(), b.data(), b.size());
    } else {
      e.text.assign(b.begin(), b.end());
    }
    entries_[name] = std::move(e);
  }
  H5Tclose(text_type);
  H5Fclose(file);
  if (ok && hex(all.h) != checksum) {
    ok = false;
    why = "checksum mismatch (stored " + checksum + ", computed " + hex(all.h) + "): the file was altered or damaged";
  }
  if (!ok) throw InputError(path_ + ": " + why + "; no state can be resumed from it");
}

CheckpointReader::~CheckpointReader() = default;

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
  b.append(reinterpret_cast<const char*>(e.d.data()), e.d.size() * sizeof(double));
  b.append(reinterpret_cast<const char*>(e.i.data()), e.i.size() * sizeof(std::int64_t));
  return b + e.text;
}

bool CheckpointReader::has(const std::string& name) const { return entries_.count(name) > 0; }

std::vector<double> CheckpointReader::read_doubles(const std::string& name, std::size_t width) const {
  const Entry& e = entry(name, 'd');
  if (e.width != width)
    fail("entry " + name + " has rows of " + std::to_string(e.width) + " values, expected " + std::to_string(width) +
         " (a checkpoint of a scene with other dimensions?)");
  return e.d;
}

std::vector<std::int64_t> CheckpointReader::read_integers(const std::string& name) const {
  return entry(name, 'i').i;
}

std::string CheckpointReader::read_text(const std::string& name) const { return entry(name, 't').text; }

}  // namespace ibdem
