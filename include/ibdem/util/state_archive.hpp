#pragma once
// The state of a run as named arrays, for checkpoints (interface.md
// "checkpoint.h5"). Components write and read themselves through these
// interfaces; the HDF5 file behind them lives in ibdem_io
// (io/checkpoint_file.hpp), so the simulation core needs no HDF5.
//
// Names are paths ("dem/particles/x"). Every array is stored as doubles or
// 64-bit integers with a row width (D for a position), so restoring is
// exact: integers and doubles round-trip bit for bit. A writer may keep
// more of the meaning (single values, grid shapes) for readers of the file
// as data; what is read back is the same either way.
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include "ibdem/util/vec.hpp"

namespace ibdem {

class StateWriter {
 public:
  virtual ~StateWriter() = default;
  virtual void write(const std::string& name, const std::vector<double>& v, std::size_t width) = 0;
  virtual void write(const std::string& name, const std::vector<std::int64_t>& v, std::size_t width) = 0;
  virtual void write_text(const std::string& name, const std::string& text) = 0;

  // One value (a file may keep it as an attribute of its group).
  virtual void scalar(const std::string& name, double x) { write(name, std::vector<double>{x}, 1); }
  virtual void integer(const std::string& name, std::int64_t x) { write(name, std::vector<std::int64_t>{x}, 1); }

  // A field on a grid, in storage order (first axis fastest): `dims` values
  // per axis, first axis first, of which `ghost` layers on each side lie
  // outside the interior; `location` says where the values sit ("cell
  // centres", "x faces", ...). Read back as a plain array.
  struct GridShape {
    std::vector<std::size_t> dims;
    int ghost = 0;
    std::string location;
  };
  virtual void grid(const std::string& name, const std::vector<double>& v, const GridShape&) { write(name, v, 1); }

  // An array written in pieces of whole rows, first row first, so that the
  // writer never holds all of it (a checkpoint on several ranks, rank 0
  // fetching the rows from every rank): begin_rows, put_rows until `rows`
  // rows are given, end_rows. Read back as if written whole by write().
  virtual void begin_rows(const std::string& name, char kind /* 'd' or 'i' */, std::size_t rows,
                          std::size_t width) = 0;
  virtual void put_rows(const std::string& name, const double* v, std::size_t rows) = 0;
  virtual void put_rows(const std::string& name, const std::int64_t* v, std::size_t rows) = 0;
  virtual void end_rows(const std::string& name) = 0;

  // Any array of doubles, Vec<D>, or integers.
  template <typename T>
  void array(const std::string& name, const std::vector<T>& v) {
    if constexpr (std::is_integral_v<T>) {
      write(name, std::vector<std::int64_t>(v.begin(), v.end()), 1);
    } else if constexpr (std::is_same_v<T, double>) {
      write(name, v, 1);
    } else {  // Vec<D> and other packs of doubles
      constexpr std::size_t w = sizeof(T) / sizeof(double);
      static_assert(sizeof(T) == w * sizeof(double) && std::is_trivially_copyable_v<T>);
      std::vector<double> flat(v.size() * w);
      for (std::size_t i = 0; i < v.size(); ++i)
        for (std::size_t k = 0; k < w; ++k) flat[i * w + k] = reinterpret_cast<const double*>(&v[i])[k];
      write(name, flat, w);
    }
  }
};

class StateReader {
 public:
  virtual ~StateReader() = default;
  // Throws InputError naming the file and the entry if it is missing or
  // its row width differs.
  virtual std::vector<double> read_doubles(const std::string& name, std::size_t width) const = 0;
  virtual std::vector<std::int64_t> read_integers(const std::string& name) const = 0;
  virtual std::string read_text(const std::string& name) const = 0;
  virtual bool has(const std::string& name) const = 0;
  // Throws InputError: "<file>: <what>".
  [[noreturn]] virtual void fail(const std::string& what) const = 0;

  // Pieces of an array: its rows (of the width it was written with), and
  // rows first .. first + n - 1 of them, without reading the rest (a
  // resumed run of many ranks reads a large checkpoint's entries in pieces,
  // each rank keeping its own). Throws InputError naming the file and the
  // entry if it is missing, of another width or shorter.
  virtual std::size_t rows(const std::string& name) const = 0;
  virtual std::vector<double> read_double_rows(const std::string& name, std::size_t width, std::size_t first,
                                               std::size_t n) const = 0;
  virtual std::vector<std::int64_t> read_integer_rows(const std::string& name, std::size_t width, std::size_t first,
                                                      std::size_t n) const = 0;
  // As array(), rows first .. first + n - 1 only.
  template <typename T>
  void array_rows(const std::string& name, std::size_t first, std::size_t n, std::vector<T>& out) const {
    if constexpr (std::is_integral_v<T>) {
      const auto v = read_integer_rows(name, 1, first, n);
      out.assign(v.begin(), v.end());
    } else if constexpr (std::is_same_v<T, double>) {
      out = read_double_rows(name, 1, first, n);
    } else {
      constexpr std::size_t w = sizeof(T) / sizeof(double);
      const auto flat = read_double_rows(name, w, first, n);
      out.resize(n);
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t k = 0; k < w; ++k) reinterpret_cast<double*>(&out[i])[k] = flat[i * w + k];
    }
  }

  double scalar(const std::string& name) const { return one(read_doubles(name, 1), name); }
  std::int64_t integer(const std::string& name) const { return one(read_integers(name), name); }

  template <typename T>
  void array(const std::string& name, std::vector<T>& out) const {
    if constexpr (std::is_integral_v<T>) {
      const auto v = read_integers(name);
      out.assign(v.begin(), v.end());
    } else if constexpr (std::is_same_v<T, double>) {
      out = read_doubles(name, 1);
    } else {
      constexpr std::size_t w = sizeof(T) / sizeof(double);
      const auto flat = read_doubles(name, w);
      out.resize(flat.size() / w);
      for (std::size_t i = 0; i < out.size(); ++i)
        for (std::size_t k = 0; k < w; ++k) reinterpret_cast<double*>(&out[i])[k] = flat[i * w + k];
    }
  }
  // As array(), and the length must be n.
  template <typename T>
  void array(const std::string& name, std::vector<T>& out, std::size_t n) const {
    array(name, out);
    if (out.size() != n)
      fail(name + " has " + std::to_string(out.size()) + " entries where this scene has " + std::to_string(n));
  }

 private:
  template <typename T>
  T one(const std::vector<T>& v, const std::string& name) const {
    if (v.size() != 1) fail(name + " is not a single value");
    return v[0];
  }
};

}  // namespace ibdem
