// The conforming cell complex (cell_complex.h).
#include "geometry/cell_complex.h"

#include <algorithm>
#include <cmath>

namespace furrow::geometry {
namespace {

constexpr int kLargeCellBuckets = 64;

int blockClass(uint32_t cap) {
  int k = 0;
  while ((4u << k) < cap) ++k;
  return k;
}

}  // namespace

uint32_t CellComplex::allocBlock(uint32_t cap) {
  const size_t k = size_t(blockClass(cap));
  if (freeBlocks_.size() <= k) freeBlocks_.resize(k + 1);
  if (!freeBlocks_[k].empty()) {
    const uint32_t s = freeBlocks_[k].back();
    freeBlocks_[k].pop_back();
    return s;
  }
  const uint32_t s = uint32_t(arena_.size());
  arena_.resize(arena_.size() + (size_t(4) << k));
  return s;
}

void CellComplex::freeBlock(uint32_t start, uint32_t cap) {
  freeBlocks_[size_t(blockClass(cap))].push_back(start);
}

int32_t CellComplex::addCell(const int32_t* verts, int n, int32_t tri, int32_t members) {
  const int32_t c = int32_t(cells_.size());
  Cell cell;
  cell.cap = 4u << blockClass(uint32_t(n));
  cell.start = allocBlock(cell.cap);
  cell.n = uint32_t(n);
  cell.tri = tri;
  cell.members = members;
  std::copy(verts, verts + n, arena_.begin() + cell.start);
  cells_.push_back(cell);
  const int32_t* v = arena_.data() + cell.start;
  for (int i = 0; i < n; ++i) edges.add(edgeKey(v[i], v[(i + 1) % n]), c);
  if (tracking_) {
    circle(c);
    if (grid_) registerCell(c);
  }
  return c;
}

void CellComplex::kill(int32_t c) {
  Cell& cell = cells_[size_t(c)];
  const int32_t* v = arena_.data() + cell.start;
  const int n = int(cell.n);
  for (int i = 0; i < n; ++i) edges.remove(edgeKey(v[i], v[(i + 1) % n]), c);
  freeBlock(cell.start, cell.cap);
  cell.n = 0;
}

Vec2d CellComplex::centroid(int32_t c) const {
  const int32_t* v = verts(c);
  const int n = size(c);
  double su = 0, sv = 0;
  for (int i = 0; i < n; ++i) su += us[size_t(v[i])];
  for (int i = 0; i < n; ++i) sv += vs[size_t(v[i])];
  return {su / n, sv / n};
}

void CellComplex::members(int32_t c, std::vector<Member>& out) const {
  out.clear();
  for (int32_t m = cells_[size_t(c)].members; m >= 0; m = memberNodes_[size_t(m)].next)
    out.push_back(memberNodes_[size_t(m)].m);
  std::reverse(out.begin(), out.end());
}

void CellComplex::addMember(int32_t c, Member m) {
  memberNodes_.push_back({m, cells_[size_t(c)].members});
  cells_[size_t(c)].members = int32_t(memberNodes_.size()) - 1;
}

int32_t CellComplex::makeMembers(const std::vector<Member>& ms) {
  int32_t head = -1;
  for (const Member& m : ms) {
    memberNodes_.push_back({m, head});
    head = int32_t(memberNodes_.size()) - 1;
  }
  return head;
}

bool CellComplex::outside(int32_t c, const Line& l) const {
  const int32_t* v = verts(c);
  for (int i = 0, n = size(c); i < n; ++i)
    if (l.at(us[size_t(v[i])], vs[size_t(v[i])]) < -eps) return false;
  return true;
}

std::pair<int32_t, int32_t> CellComplex::split(int32_t c, const Line& l) {
  const int n = size(c);
  const int32_t* v = verts(c);
  vals_.resize(size_t(n));
  double lo = INFINITY, hi = -INFINITY;
  for (int i = 0; i < n; ++i) {
    vals_[size_t(i)] = l.at(us[size_t(v[i])], vs[size_t(v[i])]);
    lo = std::min(lo, vals_[size_t(i)]);
    hi = std::max(hi, vals_[size_t(i)]);
  }
  if (lo >= -eps) return {-1, c};
  if (hi <= eps) return {c, -1};
  neg_.clear();
  pos_.clear();
  cuts_.clear();
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    const int32_t a = v[i], b = v[j];
    const double fa = vals_[size_t(i)], fb = vals_[size_t(j)];
    if (fa <= eps) neg_.push_back(a);
    if (fa >= -eps) pos_.push_back(a);
    if ((fa < -eps && fb > eps) || (fa > eps && fb < -eps)) {
      const double t = fa / (fa - fb);
      const int32_t k = addVertex(us[size_t(a)] + t * (us[size_t(b)] - us[size_t(a)]),
                                  vs[size_t(a)] + t * (vs[size_t(b)] - vs[size_t(a)]));
      neg_.push_back(k);
      pos_.push_back(k);
      cuts_.push_back({a, b, k});
    }
  }
  const int32_t tri = cells_[size_t(c)].tri, members = cells_[size_t(c)].members;
  kill(c);
  for (const Cut& cut : cuts_) insertOnEdge(cut.v, cut.w, cut.k);
  const int32_t a = addCell(neg_.data(), int(neg_.size()), tri, members);
  const int32_t b = addCell(pos_.data(), int(pos_.size()), tri, members);
  return {a, b};
}

void CellComplex::insertOnEdge(int32_t a, int32_t b, int32_t k) {
  const uint64_t key = edgeKey(a, b);
  edges.cells(key, edgeCells_);
  edges.erase(key);
  for (int32_t d : edgeCells_) {
    Cell& cell = cells_[size_t(d)];
    if (cell.n == cell.cap) {  // move to a block twice the size
      const uint32_t start = allocBlock(2 * cell.cap);
      std::copy(arena_.begin() + cell.start, arena_.begin() + cell.start + cell.n,
                arena_.begin() + start);
      freeBlock(cell.start, cell.cap);
      cell.start = start;
      cell.cap *= 2;
    }
    int32_t* v = arena_.data() + cell.start;
    const uint32_t n = cell.n;
    const uint32_t i = uint32_t(std::find(v, v + n, a) - v);
    const uint32_t at = v[(i + 1) % n] == b ? i + 1 : i;
    std::copy_backward(v + at, v + n, v + n + 1);
    v[at] = k;
    ++cell.n;
    edges.add(edgeKey(a, k), d);
    edges.add(edgeKey(k, b), d);
  }
}

void CellComplex::removeVertex(int32_t c, int32_t vid) {
  Cell& cell = cells_[size_t(c)];
  int32_t* v = arena_.data() + cell.start;
  int32_t* it = std::find(v, v + cell.n, vid);
  if (it == v + cell.n) return;
  std::copy(it + 1, v + cell.n, it);
  --cell.n;
}

// -- carving queries ---------------------------------------------------------

void CellComplex::circle(int32_t c) {
  if (cu_.size() <= size_t(c)) {
    const size_t cap = std::max<size_t>(1024, 2 * size_t(c));
    cu_.resize(cap);
    cv_.resize(cap);
    cr_.resize(cap);
  }
  const Vec2d m = centroid(c);
  double r = 0;
  const int32_t* v = verts(c);
  for (int i = 0, n = size(c); i < n; ++i)
    r = std::max(r, std::hypot(us[size_t(v[i])] - m.x, vs[size_t(v[i])] - m.y));
  cu_[size_t(c)] = m.x;
  cv_[size_t(c)] = m.y;
  cr_[size_t(c)] = r;
}

void CellComplex::bucketRange(double ulo, double vlo, double uhi, double vhi, int r[4]) const {
  auto index = [&](double x, double origin) {
    return int(std::clamp(std::trunc((x - origin) / gridSize_), 0.0, double(gridN_ - 1)));
  };
  r[0] = index(ulo, gridU_);
  r[1] = index(uhi, gridU_);
  r[2] = index(vlo, gridV_);
  r[3] = index(vhi, gridV_);
}

void CellComplex::registerCell(int32_t c) {
  const double u = cu_[size_t(c)], v = cv_[size_t(c)], rad = cr_[size_t(c)];
  int r[4];
  bucketRange(u - rad, v - rad, u + rad, v + rad, r);
  if (int64_t(r[1] - r[0] + 1) * (r[3] - r[2] + 1) > kLargeCellBuckets) {
    large_.push_back(c);
    return;
  }
  for (int i = r[0]; i <= r[1]; ++i)
    for (int j = r[2]; j <= r[3]; ++j) {
      int32_t& head = bucketHead_[size_t(i) * size_t(gridN_) + size_t(j)];
      bucketNodes_.push_back({c, head});
      head = int32_t(bucketNodes_.size()) - 1;
    }
}

void CellComplex::beginQueries(Vec2d lo, Vec2d hi, double cellSize) {
  tracking_ = true;
  grid_ = cellSize > 0;
  if (grid_) {
    gridU_ = lo.x;
    gridV_ = lo.y;
    gridSize_ = cellSize;
    gridN_ = std::max(1, int(std::ceil(std::max(hi.x - lo.x, hi.y - lo.y) / cellSize)));
    bucketHead_.assign(size_t(gridN_) * size_t(gridN_), -1);
  }
  for (int32_t c = 0; c < int32_t(cells_.size()); ++c)
    if (alive(c)) {
      circle(c);
      if (grid_) registerCell(c);
    }
}

void CellComplex::endQueries() {
  tracking_ = grid_ = false;
  for (auto* a : {&cu_, &cv_, &cr_}) std::vector<double>().swap(*a);
  std::vector<int32_t>().swap(bucketHead_);
  std::vector<BucketNode>().swap(bucketNodes_);
  std::vector<int32_t>().swap(large_);
}

void CellComplex::near(Vec2d origin, Vec2d t, Vec2d b, Vec2d tRange, Vec2d bRange,
                       const Vec2d box[2], std::vector<int32_t>& out) {
  out.clear();
  if (grid_) {
    // Dead large cells are dropped from the list as they are met.
    large_.erase(std::remove_if(large_.begin(), large_.end(), [&](int32_t c) { return !alive(c); }),
                 large_.end());
    out = large_;
    int r[4];
    bucketRange(box[0].x, box[0].y, box[1].x, box[1].y, r);
    for (int i = r[0]; i <= r[1]; ++i)
      for (int j = r[2]; j <= r[3]; ++j)
        for (int32_t e = bucketHead_[size_t(i) * size_t(gridN_) + size_t(j)]; e >= 0;
             e = bucketNodes_[size_t(e)].next)
          out.push_back(bucketNodes_[size_t(e)].cell);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  } else {
    out.resize(cells_.size());
    for (size_t c = 0; c < out.size(); ++c) out[c] = int32_t(c);
  }
  size_t kept = 0;
  for (int32_t c : out) {
    if (!alive(c)) continue;
    const double du = cu_[size_t(c)] - origin.x, dv = cv_[size_t(c)] - origin.y, r = cr_[size_t(c)];
    const double tt = du * t.x + dv * t.y, bb = du * b.x + dv * b.y;
    if (tt >= tRange.x - r && tt <= tRange.y + r && bb >= bRange.x - r && bb <= bRange.y + r)
      out[kept++] = c;
  }
  out.resize(kept);
}

size_t CellComplex::bytes() const {
  size_t b = (us.capacity() + vs.capacity()) * sizeof(double) + edges.bytes() +
             cells_.capacity() * sizeof(Cell) + arena_.capacity() * sizeof(int32_t) +
             memberNodes_.capacity() * sizeof(MemberNode) +
             (cu_.capacity() + cv_.capacity() + cr_.capacity()) * sizeof(double) +
             bucketHead_.capacity() * sizeof(int32_t) + bucketNodes_.capacity() * sizeof(BucketNode) +
             large_.capacity() * sizeof(int32_t);
  for (const auto& f : freeBlocks_) b += f.capacity() * sizeof(uint32_t);
  return b;
}

}  // namespace furrow::geometry
