# core/creatures/: joint-segment hierarchies, the graphical body and its
# mappings, the bee with its motor programs and command language, and the
# 60 Hz animation engine (thesis 3.3, 4.1, 4.2.2; issue 8).
director_add_library(creatures
  SOURCES joint_segment.cpp ranges.cpp creature.cpp gbody.cpp bee_protocol.cpp bee.cpp animation.cpp
          bvh.cpp
  DEPENDS director::segment director::body director::core Eigen3::Eigen)
