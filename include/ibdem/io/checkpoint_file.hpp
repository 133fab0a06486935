#pragma once
// checkpoint.h5: the run's state (util/state_archive.hpp) in an HDF5 file
// that also reads as data (docs/checkpoints.md has an h5py example).
//
// The writer fills `<path>.tmp` and renames it over `<path>` only once the
// file is complete and closed, so a crash during a write never destroys the
// last good checkpoint. Arrays are datasets in their natural shapes (N for
// one value per particle, N x 3 for vectors, grid fields nz x ny x nx with
// their ghost layers and location as attributes; large ones deflated),
// single values attributes of their group, text HDF5 strings; the root
// carries a format version, an index and a checksum (FNV-1a over every
// entry's name, kind, size and bytes, in name order), which the reader
// verifies before anything is used: a truncated or altered file is refused
// with a message naming it. Format 2 files (ibdem 0.5 before this layout)
// are still read.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "ibdem/util/state_archive.hpp"

namespace ibdem {

class CheckpointWriter final : public StateWriter {
 public:
  explicit CheckpointWriter(std::string path);
  ~CheckpointWriter() override;  // without commit(): removes the temporary file
  CheckpointWriter(const CheckpointWriter&) = delete;
  CheckpointWriter& operator=(const CheckpointWriter&) = delete;

  void write(const std::string& name, const std::vector<double>& v, std::size_t width) override;
  void write(const std::string& name, const std::vector<std::int64_t>& v, std::size_t width) override;
  void write_text(const std::string& name, const std::string& text) override;
  void scalar(const std::string& name, double x) override;
  void integer(const std::string& name, std::int64_t x) override;
  void grid(const std::string& name, const std::vector<double>& v, const GridShape& shape) override;
  void begin_rows(const std::string& name, char kind, std::size_t rows, std::size_t width) override;
  void put_rows(const std::string& name, const double* v, std::size_t rows) override;
  void put_rows(const std::string& name, const std::int64_t* v, std::size_t rows) override;
  void end_rows(const std::string& name) override;
  // Writes the checksum, closes and renames; throws RunError on I/O failure.
  void commit();

 private:
  struct File;
  std::unique_ptr<File> f_;
};

class CheckpointReader final : public StateReader {
 public:
  // Reads and verifies the whole file; throws InputError naming it if it
  // is missing, not HDF5, truncated, of another format or fails its checksum.
  // Large arrays are verified in pieces and read again from the file when
  // asked for (the file stays open while the reader lives), so a reader
  // holds only the small entries: every rank of a resumed 1e6-particle run
  // reads the one file (docs/parallel.md, memory).
  explicit CheckpointReader(std::string path);
  ~CheckpointReader() override;
  CheckpointReader(const CheckpointReader&) = delete;  // it owns its open file
  CheckpointReader& operator=(const CheckpointReader&) = delete;

  std::vector<double> read_doubles(const std::string& name, std::size_t width) const override;
  std::vector<std::int64_t> read_integers(const std::string& name) const override;
  std::string read_text(const std::string& name) const override;
  bool has(const std::string& name) const override;
  std::size_t rows(const std::string& name) const override;
  std::vector<double> read_double_rows(const std::string& name, std::size_t width, std::size_t first,
                                       std::size_t n) const override;
  std::vector<std::int64_t> read_integer_rows(const std::string& name, std::size_t width, std::size_t first,
                                              std::size_t n) const override;
  [[noreturn]] void fail(const std::string& what) const override;
  const std::string& path() const { return path_; }
  // The file's format version ("ibdem checkpoint 3").
  const std::string& format() const { return format_; }
  // Every entry's name, in order (tests compare checkpoints entry by entry).
  std::vector<std::string> names() const;
  // An entry as bytes: its kind, row width and data (exact comparisons).
  std::string bytes(const std::string& name) const;

 private:
  struct Entry {
    std::vector<double> d;
    std::vector<std::int64_t> i;
    std::string text;
    std::size_t width = 1;
    char kind = 'd';         // d, i or t
    std::size_t lazy = 0;    // > 0: this many values, left in the file (read on demand)
  };
  const Entry& entry(const std::string& name, char kind) const;
  // A lazy entry's values from the file (doubles or int64, as its kind).
  template <typename T>
  std::vector<T> from_file(const std::string& name, const Entry& e) const;
  template <typename T>
  std::vector<T> rows_of(const std::string& name, char kind, std::size_t width, std::size_t first, std::size_t n) const;
  std::string path_, format_;
  std::map<std::string, Entry> entries_;
  std::int64_t file_ = -1;  // the HDF5 file (hid_t), open for the lazy entries
};

}  // namespace ibdem
