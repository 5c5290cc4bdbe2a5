#pragma once
/// \file
/// Internal, not part of any public header: the CGAL kernels and their point, segment and line
/// types, shared by every CGAL translation unit (the world loader and the triangulation of
/// tlmp::abstraction, the trajectory signal of tlmp::verify), so that all decide geometry alike.
/// Linked PRIVATE as tlmp::cgal_kernel; CGAL types never reach a public header.

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

namespace tlmp::cgal {

/// Exact predicates, double constructions (filtered): the predicates are exact on input
/// doubles, which is all the triangulation, the membership tests and the signal need.
using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
using IPoint = Epick::Point_2;
using ISegment = Epick::Segment_2;
using ILine = Epick::Line_2;

/// Exact predicates and exact (lazy) constructions: wherever new points arise (Boolean set
/// operations, half-plane intersections, constraint crossings).
using Epeck = CGAL::Exact_predicates_exact_constructions_kernel;
using EPoint = Epeck::Point_2;
using ESegment = Epeck::Segment_2;
using ELine = Epeck::Line_2;

}  // namespace tlmp::cgal
