#pragma once
// The oil jet (system/jetDict, model.md §6): a rectangular column of fluid
// particles fed at its upstream end by an inlet zone of rows that move at
// the jet velocity; whenever the top row has moved one spacing the solver
// inserts a new row at the inlet plane.
//
// Lattice of the column (particleGen writes it, the solver continues it):
// rows at distances (i + 1/2) dx downstream of the inlet plane,
// i = 0 .. N-1, N = round(length/dx); in each row M = round(width/dx)
// particles at (j + 1/2 - M/2) dx across the axis, j = 0 .. M-1. Rows
// i < inletRows form the inlet zone.

#include "dictionary/Dictionary.H"

#include <vector>

namespace gearSPH
{

struct Jet
{
    Vector2 inlet = Vector2::Zero();      // [m] centre of the inlet plane (upstream end)
    Vector2 direction = Vector2(0, -1);   // unit vector downstream
    double width = 0;                     // [m] across the column
    double length = 0;                    // [m] of the column at t = 0
    double speed = 0;                     // [m/s]
    double temperature = 0;               // [K]
    int inletRows = 6;                    // rows of the inlet zone

    Vector2 velocity() const { return speed*direction; }
    // Unit vector across the column: direction turned +90 deg.
    Vector2 across() const { return perpendicular(direction); }
};

// The fastest jet speed jetDict takes [m/s]: lubricating jets run at 1 to
// 100 m/s, so a speed past it is in other units (mm/s).
constexpr double maxJetSpeed = 200;

// Reads and validates jetDict (unknown keywords are errors).
Jet readJet(const Dictionary& jetDict);

// Particles across the width, M = max(1, round(width/dx)).
int jetRowParticles(const Jet& jet, double dx);
// Rows of the column at t = 0, N = max(1, round(length/dx)).
int jetColumnRows(const Jet& jet, double dx);

// The centre of particle j (0 .. M-1) of the row across the width at
// distanceDownstream [m] from the inlet plane (the lattice above): the
// solver's inflow places its rows with this, without building a list.
Vector2 jetRowPoint(const Jet& jet, double distanceDownstream, double dx, int j);
// The particle centres of that row, j = 0 .. M-1.
std::vector<Vector2> jetRow(const Jet& jet, double distanceDownstream, double dx);

// The whole column at t = 0: rows i = 0 .. N-1 at (i + 1/2) dx.
std::vector<Vector2> jetColumn(const Jet& jet, double dx);

// A FatalError at jetDict's inlet: "the jet column starts <what>: its
// particle at (x y) m", with how to move it.
[[noreturn]] void refuseJetColumnAt(const Dictionary& jetDict, const Jet& jet, const Vector2& x,
                                    const std::string& what);

}  // namespace gearSPH
