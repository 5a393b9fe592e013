// The conforming cell complex (cell_complex.h).
#include "geometry/cell_complex.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace furrow::geometry {
namespace {


// The smallest k with 4 << k >= n.
uint32_t blockClass(uint32_t n) {
  uint32_t k = 0;
  while ((4u << k) < n) ++k;
  return k;
}

}  // namespace

uint32_t CellComplex::allocBlock(uint32_t k) {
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

void CellComplex::freeBlock(uint32_t start, uint32_t k) {
  if (freeBlocks_.size() <= k) freeBlocks_.resize(k + 1);  // none after compact()
  freeBlocks_[k].push_back(start);
}

int32_t CellComplex::addCell(const int32_t* verts, int n, int32_t tri, int32_t members) {
  if (uint32_t(n) > kMaxCellVertices) throw std::length_error("geometry: a cell of over 2^24 vertices");
  int32_t c = int32_t(cells_.size());
  if (reuseIds_ && !freeCells_.empty()) {
    c = freeCells_.back();
    freeCells_.pop_back();
  }
  Cell cell;
  cell.capLog = blockClass(uint32_t(n));
  cell.start = allocBlock(cell.capLog);
  cell.n = uint32_t(n);
  cell.tri = tri;
  cell.members = members;
  std::copy(verts, verts + n, arena_.begin() + cell.start);
  if (size_t(c) == cells_.size()) cells_.push_back(cell);
  else cells_[size_t(c)] = cell;
  const int32_t* v = arena_.data() + cell.start;
  for (int i = 0; i < n; ++i) edges.add(edgeKey(v[i], v[(i + 1) % n]), c);
  if (tracking_) registerCell(c);
  return c;
}

void CellComplex::kill(int32_t c) {
  Cell& cell = cells_[size_t(c)];
  const int32_t* v = arena_.data() + cell.start;
  const int n = int(cell.n);
  for (int i = 0; i < n; ++i) edges.remove(edgeKey(v[i], v[(i + 1) % n]), c);
  freeBlock(cell.start, cell.capLog);
  cell.n = 0;
  if (reuseIds_) freeCells_.push_back(c);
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
    if (cell.n == cell.cap()) {  // move to a block twice the size
      if (cell.n == kMaxCellVertices) throw std::length_error("geometry: a cell of over 2^24 vertices");
      const uint32_t start = allocBlock(cell.capLog + 1);
      std::copy(arena_.begin() + cell.start, arena_.begin() + cell.start + cell.n,
                arena_.begin() + start);
      freeBlock(cell.start, cell.capLog);
      cell.start = start;
      ++cell.capLog;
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

int CellComplex::bucketIndex(double x, double origin) const {
  return int(std::clamp(std::floor((x - origin) / gridSize_), 0.0, double(gridN_ - 1)));
}

bool CellComplex::slabRun(const Vec2d* poly, int n, int ra, int rb, int& i0, int& i1,
                          double widen) const {
  const double lo = ra == 0 ? -INFINITY : gridV_ + ra * gridSize_ - margin_;
  const double hi = rb == gridN_ - 1 ? INFINITY : gridV_ + (rb + 1) * gridSize_ + margin_;
  double ulo = INFINITY, uhi = -INFINITY;
  auto take = [&](double u) {
    ulo = std::min(ulo, u);
    uhi = std::max(uhi, u);
  };
  for (int k = 0; k < n; ++k) {  // the u extent of the polygon within the slab
    const Vec2d p = poly[k], q = poly[(k + 1) % n];
    if (p.y >= lo && p.y <= hi) take(p.x);
    for (double y : {lo, hi})
      if ((p.y < y && y < q.y) || (q.y < y && y < p.y))
        take(p.x + (y - p.y) / (q.y - p.y) * (q.x - p.x));
  }
  if (!(ulo <= uhi)) return false;
  i0 = bucketIndex(ulo - widen, gridU_);
  i1 = bucketIndex(uhi + widen, gridU_);
  return true;
}

// row(j, i0, i1) for every bucket row j that the convex polygon covers (with
// margin_ all round), i0..i1 its buckets in that row.
template <class F>
void CellComplex::rasterize(const Vec2d* poly, int n, F&& row) const {
  double vlo = INFINITY, vhi = -INFINITY;
  for (int k = 0; k < n; ++k) {
    vlo = std::min(vlo, poly[k].y);
    vhi = std::max(vhi, poly[k].y);
  }
  const int j0 = bucketIndex(vlo - margin_, gridV_), j1 = bucketIndex(vhi + margin_, gridV_);
  int i0, i1;
  for (int j = j0; j <= j1; ++j)
    if (slabRun(poly, n, j, j, i0, i1, margin_)) row(j, i0, i1);
}

bool CellComplex::meetsRow(int32_t c, int j, int i0, int i1) {
  const int32_t* v = verts(c);
  const int n = size(c);
  poly_.resize(size_t(n));
  for (int i = 0; i < n; ++i) poly_[size_t(i)] = vertex(v[i]);
  int a0, a1;
  return slabRun(poly_.data(), n, j, j, a0, a1, margin_) && a0 <= i1 && i0 <= a1;
}

int32_t CellComplex::rowTree(int r) {
  if (rowTree_[size_t(r)] < 0) {
    rowTree_[size_t(r)] = int32_t(bucketHead_.size() / size_t(colSlots_));
    bucketHead_.resize(bucketHead_.size() + size_t(colSlots_), -1);
    listed_.resize(listed_.size() + size_t(bitWords_), 0);
  }
  return rowTree_[size_t(r)];
}

void CellComplex::registerCell(int32_t c) {
  if (freeNodes_.empty() && bucketNodes_.size() >= collectAt_) collectNodes();
  const int32_t* v = verts(c);
  const int n = size(c);
  poly_.resize(size_t(n));
  double vlo = INFINITY, vhi = -INFINITY;
  for (int i = 0; i < n; ++i) {
    poly_[size_t(i)] = vertex(v[i]);
    vlo = std::min(vlo, poly_[size_t(i)].y);
    vhi = std::max(vhi, poly_[size_t(i)].y);
  }
  auto add = [&](int32_t k, int slot) {
    int32_t& head = bucketHead_[size_t(k) * size_t(colSlots_) + size_t(slot)];
    listed_[size_t(k) * size_t(bitWords_) + size_t(slot >> 6)] |= uint64_t(1) << (slot & 63);
    int32_t e;
    if (freeNodes_.empty()) {
      e = int32_t(bucketNodes_.size());
      bucketNodes_.push_back({c, head});
    } else {
      e = freeNodes_.back();
      freeNodes_.pop_back();
      bucketNodes_[size_t(e)] = {c, head};
    }
    head = e;
  };
  // In a row node of one row the run is the row's own; over several rows it
  // is the run over their slab, taken margin_ wider each side (the rows' own
  // crossings round differently, by far less; near() tests the row's own run).
  auto addRow = [&](int r) {
    int ra = r, rb = r;
    while (ra < treeLeaves_) {
      ra = 2 * ra;
      rb = 2 * rb + 1;
    }
    ra -= treeLeaves_;
    rb = std::min(rb - treeLeaves_, gridN_ - 1);
    int i0, i1;
    if (!slabRun(poly_.data(), n, ra, rb, i0, i1, ra < rb ? 2 * margin_ : margin_)) return;
    const int32_t k = rowTree(r);
    // the canonical column nodes of the run [i0, i1]
    for (int l = i0 + treeLeaves_, h = i1 + treeLeaves_ + 1; l < h; l >>= 1, h >>= 1) {
      if (l & 1) add(k, colSlot_[size_t(l++)]);
      if (h & 1) add(k, colSlot_[size_t(--h)]);
    }
  };
  // the canonical row nodes of the cell's rows
  const int j0 = bucketIndex(vlo - margin_, gridV_), j1 = bucketIndex(vhi + margin_, gridV_);
  for (int l = j0 + treeLeaves_, h = j1 + treeLeaves_ + 1; l < h; l >>= 1, h >>= 1) {
    if (l & 1) addRow(l++);
    if (h & 1) addRow(--h);
  }
}

void CellComplex::beginQueries(Vec2d lo, Vec2d hi, double cellSize) {
  tracking_ = true;
  if (cellSize > 0) {
    gridU_ = lo.x;
    gridV_ = lo.y;
    gridSize_ = cellSize;
    gridN_ = std::max(1, int(std::ceil(std::max(hi.x - lo.x, hi.y - lo.y) / cellSize)));
  } else {
    gridU_ = gridV_ = 0;
    gridSize_ = 1;
    gridN_ = 1;
  }
  treeLeaves_ = 1;
  while (treeLeaves_ < gridN_) treeLeaves_ *= 2;
  margin_ = 2 * eps + 1e-12 * gridSize_;
  colSlot_.assign(2 * size_t(treeLeaves_), -1);
  colSlots_ = 0;
  for (int x = 1; x < 2 * treeLeaves_; ++x) {  // nodes whose leftmost column is real
    int first = x;
    while (first < treeLeaves_) first *= 2;
    if (first - treeLeaves_ < gridN_) colSlot_[size_t(x)] = colSlots_++;
  }
  bitWords_ = (colSlots_ + 63) / 64;
  rowTree_.assign(2 * size_t(treeLeaves_), -1);
  bucketHead_.clear();
  listed_.clear();
  collectAt_ = SIZE_MAX;
  for (int32_t c = 0; c < int32_t(cells_.size()); ++c)
    if (alive(c)) registerCell(c);
  collectAt_ = std::max<size_t>(4096, 2 * bucketNodes_.size());
}

void CellComplex::collectNodes() {
  size_t live = 0;
  for (size_t i = 0; i < bucketHead_.size(); ++i) {
    for (int32_t* link = &bucketHead_[i]; *link >= 0;) {
      const int32_t e = *link;
      if (alive(bucketNodes_[size_t(e)].cell)) {
        ++live;
        link = &bucketNodes_[size_t(e)].next;
      } else {
        *link = bucketNodes_[size_t(e)].next;
        freeNodes_.push_back(e);
      }
    }
    const size_t k = i / size_t(colSlots_), slot = i % size_t(colSlots_);
    if (bucketHead_[i] < 0) listed_[k * size_t(bitWords_) + slot / 64] &= ~(uint64_t(1) << (slot % 64));
  }
  collectAt_ = std::max<size_t>(4096, 2 * live);
}

void CellComplex::endQueries() {
  tracking_ = false;
  reuseIds_ = true;
  std::vector<int32_t>().swap(bucketHead_);
  std::vector<int32_t>().swap(colSlot_);
  std::vector<int32_t>().swap(rowTree_);
  std::vector<uint64_t>().swap(listed_);
  std::vector<BucketNode>().swap(bucketNodes_);
  std::vector<int32_t>().swap(freeNodes_);
  std::vector<uint32_t>().swap(stamp_);
}

void CellComplex::compact(PeakMeter& meter) {
  const size_t nEdges = edges.size();
  edges = EdgeMap();  // rebuilt from the cells below
  cells_.erase(std::remove_if(cells_.begin(), cells_.end(), [](const Cell& c) { return c.n == 0; }),
               cells_.end());
  meter.note(cells_.size() * sizeof(Cell));  // shrinking copies them
  cells_.shrink_to_fit();
  pack(meter);
  edges.reserve(nEdges);
  meter.note();
  for (int32_t c = 0; c < int32_t(cells_.size()); ++c) {
    const int32_t* v = verts(c);
    const int n = size(c);
    for (int i = 0; i < n; ++i) edges.add(edgeKey(v[i], v[(i + 1) % n]), c);
  }
}

void CellComplex::pack(PeakMeter& meter) {
  size_t slots = 0;
  for (const Cell& c : cells_)
    if (c.n > 0) slots += c.cap();
  std::vector<int32_t> arena;
  arena.reserve(slots);
  for (Cell& c : cells_) {
    if (c.n == 0) continue;
    const uint32_t start = uint32_t(arena.size());
    arena.insert(arena.end(), arena_.begin() + c.start, arena_.begin() + c.start + c.n);
    arena.resize(start + c.cap());
    c.start = start;
  }
  meter.note(arena.capacity() * sizeof(int32_t));  // the old and new arenas
  arena_.swap(arena);
  std::vector<int32_t>().swap(arena);
  std::vector<std::vector<uint32_t>>().swap(freeBlocks_);
  std::vector<int32_t>().swap(freeCells_);
}

void CellComplex::near(const Vec2d* poly, int n, std::vector<int32_t>& out) {
  out.clear();
  if (stamp_.size() < cells_.size()) stamp_.resize(cells_.size() + cells_.size() / 2, 0);
  const uint32_t q = ++query_;
  rasterize(poly, n, [&](int j, int i0, int i1) {
    for (int r = j + treeLeaves_; r >= 1; r >>= 1) {  // the row nodes over row j
      const int32_t k = rowTree_[size_t(r)];
      if (k < 0) continue;
      int32_t* heads = bucketHead_.data() + size_t(k) * size_t(colSlots_);
      uint64_t* bits = listed_.data() + size_t(k) * size_t(bitWords_);
      const bool ownRow = r >= treeLeaves_;
      // every column node whose segment meets [i0, i1] (the ancestors of those
      // leaves: consecutive slots per level), its list if not empty
      for (int l = i0 + treeLeaves_, h = i1 + treeLeaves_; l >= 1; l >>= 1, h >>= 1) {
        const int s0 = colSlot_[size_t(l)], s1 = colSlot_[size_t(h)];
        for (int w = s0 >> 6; w <= s1 >> 6; ++w) {
          uint64_t word = bits[w];
          if (w == s0 >> 6) word &= ~uint64_t(0) << (s0 & 63);
          if (w == s1 >> 6 && (s1 & 63) != 63) word &= (uint64_t(1) << ((s1 & 63) + 1)) - 1;
          for (; word; word &= word - 1) {
            const int slot = (w << 6) + __builtin_ctzll(word);
            for (int32_t* link = &heads[slot]; *link >= 0;) {  // dead cells are unlinked as met
              const int32_t e = *link;
              const int32_t c = bucketNodes_[size_t(e)].cell;
              if (alive(c)) {
                if (stamp_[size_t(c)] != q && (ownRow || meetsRow(c, j, i0, i1))) {
                  stamp_[size_t(c)] = q;
                  out.push_back(c);
                }
                link = &bucketNodes_[size_t(e)].next;
              } else {
                *link = bucketNodes_[size_t(e)].next;
                freeNodes_.push_back(e);
              }
            }
            if (heads[slot] < 0) bits[w] &= ~(uint64_t(1) << (slot & 63));
          }
        }
      }
    }
  });
  std::sort(out.begin(), out.end());
}

size_t CellComplex::bytes() const {
  size_t b = (us.capacity() + vs.capacity()) * sizeof(double) + edges.bytes() +
             cells_.capacity() * sizeof(Cell) + freeCells_.capacity() * sizeof(int32_t) + arena_.capacity() * sizeof(int32_t) +
             memberNodes_.capacity() * sizeof(MemberNode) + (bucketHead_.capacity() + colSlot_.capacity() + rowTree_.capacity()) * sizeof(int32_t) + listed_.capacity() * sizeof(uint64_t) + bucketNodes_.capacity() * sizeof(BucketNode) +
             freeNodes_.capacity() * sizeof(int32_t) + stamp_.capacity() * sizeof(uint32_t);
  for (const auto& f : freeBlocks_) b += f.capacity() * sizeof(uint32_t);
  return b + freeBlocks_.capacity() * sizeof(freeBlocks_[0]);
}

}  // namespace furrow::geometry
