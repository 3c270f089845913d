# A roadmap vertex in algebraic configuration-space coordinates.
float64[] coordinates
# event | critical | link | query | join
string kind
uint32 component
