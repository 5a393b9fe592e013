// A conforming complex of convex cells in UV space (geometry method,
// docs/geometry.md): the base triangles, split by every groove's lines
// until each cell is one plane of the heightfield rule.
//
// Cells are convex polygons given as lists of vertex ids; every vertex is
// shared by id, and every cell edge (u, w) is exactly an edge of the cell(s)
// across it: when a split creates a vertex on an edge, the vertex is
// inserted into the neighbouring cells' boundaries too (they stay convex:
// the vertex is collinear). So the lifted mesh has no T-junctions (no
// cracks), and a wall between two cells is found on their common edge.
//
// Adjacency is topological (edge -> cells, by vertex id), so cells of base
// triangles that overlap in UV (mirrored or stacked UV layouts) never
// interact; only the splitting lines look at coordinates. Each cell keeps
// its base triangle and its groove memberships (strip, facet); splits copy
// both. While carving, a grid index finds the cells that meet a strip
// without looking at every cell: a square grid of buckets, indexed by a
// segment tree over its rows whose every node holds a segment tree over the
// columns. A cell's rows are O(log n) canonical row nodes, and in each its
// column run over those rows is O(log n) canonical column nodes, so a cell
// costs O(log^2 n) nodes however many rows it spans (a cell above the groove
// being carved spans every row above it, and is split again by each
// groove: registering it in each row made carving parallel grooves cost
// rows x grooves). A query for a strip rasterises the strip into its rows
// and visits, per row, the ancestors of the row and of its columns; a cell
// met through a node of several rows is listed only if its own run in that
// row meets the strip's (the test the per-row registration made), so the
// candidates are the same as bucket rows of their own would give.
//
// Storage: vertex lists live in one arena in blocks of 4, 8, 16, ...
// slots, recycled through free lists when cells die; memberships are a
// shared singly linked list (a split's two parts share their parent's), so
// no cell costs a heap allocation of its own.
#pragma once
#include <cstdint>
#include <vector>

#include "core/vec.h"
#include "geometry/edge_map.h"
#include "geometry/peak_meter.h"
#include "geometry/strip.h"

namespace furrow::geometry {

struct Member {
  int32_t strip = -1, facet = -1;  // strip -1: the ground (no groove)
  bool ground() const { return strip < 0; }
  bool operator==(const Member& o) const { return strip == o.strip && facet == o.facet; }
  bool operator!=(const Member& o) const { return !(*this == o); }
};

class CellComplex {
 public:
  explicit CellComplex(double eps) : eps(eps) {}
  const double eps;  // signed distances within eps count as on a line

  int32_t addVertex(double u, double v) {
    us.push_back(u);
    vs.push_back(v);
    return int32_t(us.size()) - 1;
  }
  Vec2d vertex(int32_t v) const { return {us[size_t(v)], vs[size_t(v)]}; }

  // A new cell with vertices verts[0..n) (convex, either orientation).
  int32_t addCell(const int32_t* verts, int n, int32_t tri, int32_t members);
  void kill(int32_t c);
  bool alive(int32_t c) const { return cells_[size_t(c)].n > 0; }
  size_t cellCount() const { return cells_.size(); }  // ids in use or dead
  int size(int32_t c) const { return int(cells_[size_t(c)].n); }
  const int32_t* verts(int32_t c) const { return arena_.data() + cells_[size_t(c)].start; }
  int32_t tri(int32_t c) const { return cells_[size_t(c)].tri; }
  int32_t membersOf(int32_t c) const { return cells_[size_t(c)].members; }
  Vec2d centroid(int32_t c) const;

  // Memberships in the order they were added.
  void members(int32_t c, std::vector<Member>& out) const;
  void addMember(int32_t c, Member m);
  // A new membership list holding `ms` in order.
  int32_t makeMembers(const std::vector<Member>& ms);

  // Split cell c by `line`: {negative part, positive part}; a part is -1
  // when empty, and the cell is returned unchanged when the line does not
  // cross it (vertices within eps count as on it).
  std::pair<int32_t, int32_t> split(int32_t c, const Line& line);
  // True when the cell lies (within eps) on the line's positive side.
  bool outside(int32_t c, const Line& line) const;
  // Put vertex k (on segment a-b) into every live cell with edge a-b.
  void insertOnEdge(int32_t a, int32_t b, int32_t k);
  // Remove the first occurrence of vertex v from cell c's list.
  void removeVertex(int32_t c, int32_t v);

  // Carving queries: index the live cells (and all later ones) in square
  // buckets of cellSize over [lo, hi] (one bucket when cellSize <= 0);
  // endQueries() frees the index, and from then on the ids of dead cells are
  // reused (the later phases hold live cells only).
  void beginQueries(Vec2d lo, Vec2d hi, double cellSize);
  void endQueries();
  // Live cells, ascending, listed in a bucket that the convex polygon
  // poly[0..n) covers: every cell that meets it (and a few near it).
  void near(const Vec2d* poly, int n, std::vector<int32_t>& out);

  // Renumber the live cells 0.. in their old order, pack their vertex
  // lists and rebuild the edge map at their size (after carving, before any
  // id is reused: every order the later phases walk in is kept, cells by id
  // and each edge's cells, which are ascending while no id is reused).
  void compact(PeakMeter& meter);
  // Pack the live cells' vertex lists into an arena of their size and drop
  // the free lists (after the last phase that makes cells: merging leaves
  // most blocks free; a later cell would take a new id).
  void pack(PeakMeter& meter);

  // Bytes of every array the complex holds (capacities; the edge map's
  // largest since the meter's last note, a rehash's two tables included).
  size_t bytes() const;

  std::vector<double> us, vs;  // vertex coordinates
  EdgeMap edges;

 private:
  // 16 bytes: a floor's carving makes millions, most of them split again.
  struct Cell {
    uint32_t start = 0;       // into arena_
    uint32_t n : 24, capLog : 8;  // vertices; the block holds 4 << capLog
    int32_t tri = -1, members = -1;
    Cell() : n(0), capLog(0) {}
    uint32_t cap() const { return 4u << capLog; }
  };
  static constexpr uint32_t kMaxCellVertices = (1u << 24) - 1;
  struct MemberNode {
    Member m;
    int32_t next;
  };
  struct BucketNode {
    int32_t cell, next;
  };
  uint32_t allocBlock(uint32_t capLog);
  void freeBlock(uint32_t start, uint32_t capLog);

  // The bucket columns [i0, i1] that the convex polygon covers within bucket
  // rows ra..rb (their slab widened by margin_, the polygon's u extent in it
  // by `widen`; the first and last rows and columns extend to infinity);
  // false when it misses the slab.
  bool slabRun(const Vec2d* poly, int n, int ra, int rb, int& i0, int& i1, double widen) const;
  // row(j, i0, i1) for every bucket row j the polygon covers.
  template <class F>
  void rasterize(const Vec2d* poly, int n, F&& row) const;
  // Does live cell c's own run in bucket row j meet columns [i0, i1]?
  bool meetsRow(int32_t c, int j, int i0, int i1);
  void registerCell(int32_t c);
  // The ordinal of row node r's column tree (allocated on first use).
  int32_t rowTree(int r);
  // Unlink the nodes of dead cells from every bucket (a query unlinks only
  // those it meets, and a split cell spanning many rows leaves nodes in
  // rows no later strip visits): run when the nodes in use reach twice the
  // live ones of the last collection, so memory stays within twice the live
  // index and the sweeps cost O(1) a node. Lists keep their order.
  void collectNodes();
  int bucketIndex(double x, double origin) const;

  std::vector<Cell> cells_;
  std::vector<int32_t> freeCells_;  // dead ids to reuse (after carving: no index holds ids)
  bool reuseIds_ = false;
  std::vector<int32_t> arena_;
  std::vector<std::vector<uint32_t>> freeBlocks_;  // by log2(cap / 4)
  std::vector<MemberNode> memberNodes_;
  // Carving index (empty outside carving).
  bool tracking_ = false;
  double gridU_ = 0, gridV_ = 0, gridSize_ = 1, margin_ = 0;
  int gridN_ = 1;
  int treeLeaves_ = 1;              // rows and columns rounded up to a power of two
  // Segment tree nodes 1 .. 2 treeLeaves_ - 1 (leaf of row or column j:
  // treeLeaves_ + j). colSlot_: a column node's head within its row node's
  // tree (-1: the node covers no real column); rowTree_: a row node's tree
  // (its ordinal k: heads from k colSlots_, bits from k bitWords_; -1: no
  // cell listed there yet). Column slots follow node order, so one level's
  // nodes are consecutive slots.
  std::vector<int32_t> colSlot_, rowTree_;
  int colSlots_ = 0, bitWords_ = 0;
  std::vector<int32_t> bucketHead_;  // colSlots_ list heads per row node in use
  std::vector<uint64_t> listed_;     // per row node in use: a bit per non-empty list
                                     // (a strip across the grid skips the empty ones)
  std::vector<BucketNode> bucketNodes_;
  std::vector<int32_t> freeNodes_;
  size_t collectAt_ = 0;  // bucketNodes_ size that triggers collectNodes()
  std::vector<uint32_t> stamp_;     // per cell: the last query that listed it
  uint32_t query_ = 0;
  std::vector<Vec2d> poly_;
  // Scratch of split().
  std::vector<double> vals_;
  std::vector<int32_t> neg_, pos_;
  struct Cut {
    int32_t v, w, k;
  };
  std::vector<Cut> cuts_;
  std::vector<int32_t> edgeCells_;
};

}  // namespace furrow::geometry
