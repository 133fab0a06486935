#include "ibdem/app/insertion.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <string_view>
#include <unordered_map>

#include "ibdem/util/error.hpp"

namespace ibdem {

namespace {

// One cell of a particle file as a finite number. As strtod took them:
// leading blanks and a plus sign allowed, nothing after the number.
bool finite_cell(std::string_view c, double& v) {
  const char* b = c.data();
  const char* e = b + c.size();
  while (b < e && (*b == ' ' || *b == '\t')) ++b;
  if (b + 1 < e && *b == '+' && b[1] != '-') ++b;
  const auto [end, ec] = std::from_chars(b, e, v);
  return ec == std::errc() && end == e && end != b && std::isfinite(v);
}

}  // namespace

void scan_particle_csv(const std::string& path, int dim, const std::function<void(const FileParticle&)>& row) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read the particle file");
  const std::size_t ncol = 2 * dim + 1;
  const std::string expect = dim == 3 ? "x,y,z,vx,vy,vz,diameter" : "x,y,vx,vy,diameter";
  std::size_t rows = 0;
  std::string line;
  std::vector<std::string_view> cells;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    cells.clear();
    for (std::size_t from = 0;;) {
      const std::size_t comma = line.find(',', from);
      cells.emplace_back(line.data() + from, (comma == std::string::npos ? line.size() : comma) - from);
      if (comma == std::string::npos) break;
      from = comma + 1;
      if (from == line.size()) break;  // a trailing comma adds no column (as the reader always took it)
    }
    double v0;
    if (rows == 0 && !finite_cell(cells[0], v0)) {  // a header, before the first row only
      std::string h;
      for (auto c : cells) {
        if (!h.empty()) h += ',';
        h.append(c);
      }
      if (h != expect)
        throw InputError(path + ":" + std::to_string(lineno) + ": header is \"" + h + "\"; a " +
                         std::to_string(dim) + "-D scene expects \"" + expect + "\"");
      continue;
    }
    if (cells.size() != ncol)
      throw InputError(path + ":" + std::to_string(lineno) + ": " + std::to_string(cells.size()) +
                       " columns; a " + std::to_string(dim) + "-D scene expects " + std::to_string(ncol) + " (" +
                       expect + ")");
    double v[7];
    for (std::size_t c = 0; c < ncol; ++c)
      if (!finite_cell(cells[c], v[c]))
        throw InputError(path + ":" + std::to_string(lineno) + ": column " + std::to_string(c + 1) + " \"" +
                         std::string(cells[c]) + "\" is not a finite number");
    FileParticle fp;
    for (int k = 0; k < dim; ++k) {
      fp.x[k] = v[k];
      fp.v[k] = v[dim + k];
    }
    fp.diameter = v[2 * dim];
    if (!(fp.diameter > 0))
      throw InputError(path + ":" + std::to_string(lineno) + ": diameter " + std::string(cells[2 * dim]) +
                       " must be > 0 m");
    row(fp);
    ++rows;
  }
  if (rows == 0) throw InputError(path + ": the particle file holds no particles");
}

std::vector<FileParticle> read_particle_csv(const std::string& path, int dim) {
  std::vector<FileParticle> out;
  scan_particle_csv(path, dim, [&](const FileParticle& fp) { out.push_back(fp); });
  return out;
}

namespace {

// A hash grid of placed spheres, for overlap tests during insertion.
template <int D>
class PlacementGrid {
 public:
  PlacementGrid(const Scene& s, double cell) : s_(s), cell_(cell) {}
  bool overlaps(const Vec<D>& x, double r, const Particles<D>& p) const {
    std::array<long, 3> c = cell_of(x);
    std::array<long, 3> o{0, 0, 0};
    for (o[2] = (D == 3 ? -1 : 0); o[2] <= (D == 3 ? 1 : 0); ++o[2])
      for (o[1] = -1; o[1] <= 1; ++o[1])
        for (o[0] = -1; o[0] <= 1; ++o[0]) {
          std::array<long, 3> q = c;
          for (int k = 0; k < D; ++k) q[k] = wrap(k, c[k] + o[k]);
          auto it = cells_.find(key(q));
          if (it == cells_.end()) continue;
          for (std::uint32_t j : it->second) {
            Vec<D> d = p.x[j] - x;
            for (int k = 0; k < D; ++k)
              if (s_.periodic[k]) {
                const double L = s_.upper[k] - s_.lower[k];
                d[k] -= L * std::round(d[k] / L);
              }
            const double m = r + p.radius[j];
            if (dot(d, d) < m * m) return true;
          }
        }
    return false;
  }
  void add(const Vec<D>& x, std::uint32_t i) { cells_[key(cell_of(x))].push_back(i); }

 private:
  long ncell(int k) const { return std::max(1L, static_cast<long>((s_.upper[k] - s_.lower[k]) / cell_)); }
  long wrap(int k, long c) const {
    if (!s_.periodic[k]) return c;
    const long n = ncell(k);
    return ((c % n) + n) % n;
  }
  std::array<long, 3> cell_of(const Vec<D>& x) const {
    std::array<long, 3> c{0, 0, 0};
    for (int k = 0; k < D; ++k)
      c[k] = std::min(ncell(k) - 1, static_cast<long>((x[k] - s_.lower[k]) / (s_.upper[k] - s_.lower[k]) * ncell(k)));
    return c;
  }
  static long long key(const std::array<long, 3>& c) { return (c[0] * 1000003LL + c[1]) * 1000003LL + c[2]; }

  const Scene& s_;
  double cell_;
  std::unordered_map<long long, std::vector<std::uint32_t>> cells_;
};

double gaussian_diameter(const SpeciesSpec& sp, std::mt19937_64& rng) {
  if (sp.diameter_std <= 0) return sp.diameter_mean;
  std::normal_distribution<double> g(sp.diameter_mean, sp.diameter_std);
  for (;;) {
    const double d = g(rng);
    if (std::abs(d - sp.diameter_mean) <= 3 * sp.diameter_std) return d;  // cut at 3 std
  }
}

}  // namespace

template <int D>
void create_particles(const Scene& s, std::mt19937_64& rng, Particles<D>& p, const InsideSolid<D>& in_solid) {
  double dmax = 0;
  for (const auto& sp : s.species)
    dmax = std::max(dmax, sp.file.empty() ? sp.diameter_mean + 3 * sp.diameter_std : 0.0);
  std::vector<std::vector<FileParticle>> files(s.species.size());
  for (std::size_t k = 0; k < s.species.size(); ++k)
    if (!s.species[k].file.empty()) {
      files[k] = read_particle_csv(s.species[k].file, D);
      for (const auto& fp : files[k]) dmax = std::max(dmax, fp.diameter);
    }
  PlacementGrid<D> grid(s, dmax);
  std::size_t count = p.size();
  for (std::size_t k = 0; k < s.species.size(); ++k)
    count += s.species[k].file.empty() ? static_cast<std::size_t>(s.species[k].count) : files[k].size();
  p.reserve(count);  // no doubling of every field on the way (1e6 particles: ~170 MB; docs/parallel.md)
  std::int64_t next_id = 0;
  for (std::size_t k = 0; k < s.species.size(); ++k) {
    const SpeciesSpec& sp = s.species[k];
    const MaterialSpec& m = s.materials[sp.material];
    Vec<D> v0, sp_x;
    for (int a = 0; a < D; ++a) v0[a] = sp.velocity[a];
    Spin<D> w0;
    if constexpr (D == 3) w0 = {{sp.angular_velocity[0], sp.angular_velocity[1], sp.angular_velocity[2]}};
    else w0 = sp.angular_velocity[2];
    const std::string where = s.file + ": [[particles]] #" + std::to_string(k + 1) + " (" + m.name + ")";
    if (!sp.file.empty()) {
      int row = 0;
      for (const auto& fp : files[k]) {
        ++row;
        Vec<D> x, v;
        for (int a = 0; a < D; ++a) {
          x[a] = fp.x[a];
          v[a] = fp.v[a];
          const double r = 0.5 * fp.diameter;
          // A settled particle may press into a wall, by less than max_overlap.
          const double in = r * (1 - s.dem.max_overlap);
          const bool inside = s.periodic[a] ? (x[a] >= s.lower[a] && x[a] <= s.upper[a])
                                            : (x[a] - in >= s.lower[a] && x[a] + in <= s.upper[a]);
          if (!inside)
            throw InputError(where + ": particle " + std::to_string(row) + " of " + sp.file + " at " + "xyz"[a] +
                             " = " + std::to_string(x[a]) + " m lies outside the domain, or overlaps a wall by more "
                             "than [dem] max_overlap of its radius");
        }
        p.add(x, v, w0, 0.5 * fp.diameter, m.density, sp.material, next_id++);
      }
      std::vector<FileParticle>().swap(files[k]);  // read: its memory back
      continue;
    }
    // Random sequential insertion, largest first for a denser reachable packing.
    std::vector<double> diam(sp.count);
    for (auto& d : diam) d = gaussian_diameter(sp, rng);
    std::sort(diam.begin(), diam.end(), std::greater<>());
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const long max_attempts = 20000;
    int placed = 0;
    for (double d : diam) {
      const double r = 0.5 * d;
      bool ok = false;
      for (long att = 0; att < max_attempts && !ok; ++att) {
        for (int a = 0; a < D; ++a) {
          double lo = sp.insert_lower[a], hi = sp.insert_upper[a];
          if (!s.periodic[a] || lo > s.lower[a] || hi < s.upper[a]) { lo += r; hi -= r; }
          if (hi < lo)
            throw InputError(where + ": the insertion region is thinner along " + std::string(1, "xyz"[a]) +
                             " than a particle diameter (" + std::to_string(d) + " m); enlarge insert");
          sp_x[a] = lo + (hi - lo) * u(rng);
        }
        ok = !grid.overlaps(sp_x, r, p) && !(in_solid && in_solid(sp_x, r));
      }
      if (!ok)
        throw InputError(where + ": could place only " + std::to_string(placed) + " of " + std::to_string(sp.count) +
                         " particles without overlap in the insertion region; enlarge insert (or the domain) "
                         "or lower count");
      grid.add(sp_x, static_cast<std::uint32_t>(p.size()));
      p.add(sp_x, v0, w0, r, m.density, sp.material, next_id++);
      ++placed;
    }
  }
}

template void create_particles<2>(const Scene&, std::mt19937_64&, Particles<2>&, const InsideSolid<2>&);
template void create_particles<3>(const Scene&, std::mt19937_64&, Particles<3>&, const InsideSolid<3>&);

}  // namespace ibdem
