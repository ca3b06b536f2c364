#pragma once
// Sources and sinks inside the domain of the Richards solver (richards.sources), pure functions
// of one cell, and Thiem's steady drawdown they are checked against.
//
// A well spreads a prescribed rate Q (m³/s in 3-D, m²/s per metre of width in 2-D; > 0 injects,
// < 0 pumps) over the N cells of its region, each of the same volume:
//
//   q_cell = Q / N                                    (inflow into the cell, m³/s)
//
// A drain is a seepage-type sink: water leaves where the pore water pressure exceeds the
// drain's h_d (the pipe's pressure head, 0 for a drain open to the air), in proportion to the
// excess, through its conductance C (m²/s in 3-D, m/s per metre of width in 2-D) shared among
// its cells as Q is:
//
//   q_cell = −(C / N) (h − h_d)⁺                      (never an inflow; 0 where h <= h_d)
//
// so a drain in unsaturated soil (h < 0 <= h_d) takes nothing, and with C large against the
// soil's own conductance around the drain (K_s Δx in 3-D, K_s in 2-D) its cells stay near
// h = h_d wherever the soil brings water: the ideal drain held at h_d where saturated is the
// limit C → ∞, without the face-by-face switching of the seepage face (the law is continuous
// in h, and Newton needs only its slope, −C/N above h_d).
//
// Thiem (1906): steady radial flow to a well of rate Q (pumping, Q > 0 here) fully penetrating
// a confined aquifer of transmissivity T = K b, with the head held at radius R:
//
//   s(r) = Q / (2π T) ln(R / r)                       (drawdown at radius r <= R)
//
// A square of side 2L whose edges are held at one head, with the well at its centre, has the
// same potential near the well as the circle of its conformal radius about the centre,
// R = 8 √π L / Γ(1/4)² = 1.07871 L, up to terms of order (r/L)⁴ (the square's four-fold
// symmetry). (The Schwarz-Christoffel map of the unit disk onto the square,
// f(z) = R ∫₀^z dζ / √(1 + ζ⁴), sends e^{iπ/4} to the corner at R e^{iπ/4} Γ(1/4)² / (4 √(2π)).)

namespace granflow {

struct SourceFlow {
  double q = 0.0;   // inflow into the cell, m³/s (m²/s per metre of width in 2-D)
  double dq = 0.0;  // dq / dh
};

// A well's share in one of its `cells` cells.
inline SourceFlow wellFlow(double rate, long long cells) {
  return {rate / static_cast<double>(cells), 0.0};
}

// A drain's flow from a cell at pressure head h.
inline SourceFlow drainFlow(double conductance, long long cells, double h, double drain_head) {
  if (!(h > drain_head)) return {0.0, 0.0};
  const double c = conductance / static_cast<double>(cells);
  return {-c * (h - drain_head), -c};
}

// Thiem's drawdown s(r) (m) for pumping rate `rate` (m³/s), transmissivity (m²/s) and radius of
// influence (m).
double thiemDrawdown(double rate, double transmissivity, double influence_radius, double r);

// The conformal radius of a square of half-width `half_width`: the R of Thiem's formula for a
// square held at one head along its edges.
double squareConformalRadius(double half_width);

}  // namespace granflow
