#pragma once
// Inputs shared by the micro-benchmarks: seeded random numbers, regular polygons and
// closed meshes generated in memory.

#include <cstdint>
#include <random>
#include <string>

#include "tippick/geometry/mesh.h"
#include "tippick/geometry/polygon.h"

namespace tippick::bench {

/// Seeded uniform numbers from 53 random bits; not std::uniform_real_distribution,
/// whose algorithm differs between standard libraries, so every machine times the
/// same cases.
class Random {
 public:
  explicit Random(std::uint32_t seed) : engine_(seed) {}
  double Uniform(double a, double b);

 private:
  std::mt19937 engine_;
};

/// Regular N-gon of circumradius r (m), CCW, with a horizontal bottom edge (edge 0)
/// whose midpoint is the origin, so it rests on edge 0.
Polygon RegularPolygon(int n, double circumradius);

/// Finger distance of the regular-polygon benchmarks, for even n: apothem +
/// circumradius, halfway between the distance of opposite edges (2 x apothem) and the
/// diameter (2 x circumradius), so opposite edges pair at every n. (2 x apothem x 1.02
/// exceeds the diameter from n = 16 on, where nothing pairs.)
double OppositeEdgeDelta(int n, double circumradius);

/// A closed frustum (bottom radius 35 mm, top 29 mm, height 125 mm, metres, z up) of
/// exactly `faces` triangles, faces even: segments x bands on the side plus two fans.
TriangleMesh FrustumMesh(int faces);

/// Binary STL bytes of a mesh (little-endian floats, facet normals filled in).
std::string ToBinaryStl(const TriangleMesh& mesh);

/// ASCII OFF text of a mesh.
std::string ToOff(const TriangleMesh& mesh);

/// Registers BM_AnalyticPlanBundled/<object> and BM_OmplPlanBundled/<planner>/<object> for each data/objects/*.yaml
/// (planning_bench.cc); called from main, since the list depends on the data folder.
void RegisterBundledPlanBenchmarks();

}  // namespace tippick::bench
