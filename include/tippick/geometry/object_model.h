#pragma once
/// The rigid object to pick: its planar shape and mass properties.

#include <optional>
#include <string>

#include "tippick/geometry/polygon.h"

namespace tippick {

/// Where an ObjectModel's centre of mass came from.
enum class ComSource {
  kGiven,          ///< `com:` in the object file
  kSolidCentroid,  ///< centroid of a closed mesh's solid, projected
  kAreaCentroid,   ///< centroid of the planar outline
};

/// A rigid object on the plane of motion. Body frame = the polygon's coordinates.
struct ObjectModel {
  std::string name;
  Polygon polygon;
  double mass = 0.0;  ///< kg, > 0
  Vec2 com;           ///< body frame, m
  ComSource com_source = ComSource::kAreaCentroid;
  std::optional<double> mu_finger;       ///< object-finger friction, if the file gives it
  std::optional<double> mu_ground;       ///< object-ground friction, if the file gives it
  std::string ground_surface;            ///< surface name when the file names one
  std::optional<int> rest_edge;          ///< resting edge index at the start, if given
  std::string mesh_file;                 ///< the mesh file the shape was read from; empty for a polygon
};

}  // namespace tippick
