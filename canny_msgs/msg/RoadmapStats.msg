# Statistics of a built roadmap (thesis ch. 4).

# Content hash of robot + planning group + scene the roadmap was built for.
string key
# "roadmap" (silhouette roadmap of free space, ch. 4), "cells" (certified
# cell decomposition) or "voronoi" (simplified Voronoi diagram, ch. 5)
string planner

uint32 dimension
uint32 strata
uint32 silhouette_curves
uint32 critical_points
# Events whose x1 is no critical value: curves meet and run on through there
# and the slices keep their topology (docs/roadmap.md), so no slice is built.
uint32 joins
uint32 slices
uint32 nodes
uint32 edges
uint32 components

# Cell decomposition only: certified free, certified blocked and undecided
# cells (components then counts the components of the non-blocked cells).
uint32 free_cells
uint32 blocked_cells
uint32 undecided_cells

# Seconds spent building (0 when loaded from the cache).
float64 build_time
bool loaded_from_cache

# True when every topological decision was certified; otherwise
# `undecided` counts the places left undecided and `message` says why.
bool certified
uint32 undecided
string message
