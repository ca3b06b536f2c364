#pragma once
// PLIC geometry: planes cutting rectangular cells, and interface normals from volume fractions.
//
// A cell is the box [0,d0]x[0,d1]x[0,d2] with coordinates x measured from its LOWER corner. An
// interface plane m.x = alpha divides it; the heavy phase ("fluid") is the part where
// m.x <= alpha, so m points out of the fluid (m ~ -grad gamma). m need not be normalised.
//
//   forward problem  c = cutVolumeFraction(m, alpha): the fraction of the cell with m.x <= alpha;
//   inverse problem  alpha = planeConstant(m, c):     the plane of normal m that cuts fraction c.
//
// Both use the analytic relations of Scardovelli & Zaleski (2000, J. Comput. Phys. 164, 228-237,
// "Analytical relations connecting linear interfaces and volume fractions in rectangular grids"):
// scaling x_i = d_i xi_i maps the cell to the unit cube with normal n_i = m_i d_i; reflecting axes
// with n_i < 0 and dividing by sum|n_i| gives 0 <= n1 <= n2 <= n3, n1 + n2 + n3 = 1, a in [0, 1];
// the symmetry V(a) = 1 - V(1 - a) leaves a <= 1/2, where
//   6 n1 n2 n3 V = a^3 - H(a-n1)(a-n1)^3 - H(a-n2)(a-n2)^3 - H(a-n3)(a-n3)^3 + H(a-n1-n2)(...)^3.
// The pieces are evaluated in a factored form, e.g. [a^3 - (a-n1)^3] / n1 = 3a^2 - 3a n1 + n1^2,
// so that nothing is divided by a vanishing n1 (2-D is the exact limit n1 = 0, 1-D n1 = n2 = 0).
// The inverse is closed-form (cube root, quadratic, linear, and S&Z's trigonometric cubic roots)
// polished by a bracketed Newton step, so planeConstant(cutVolumeFraction(.)) round-trips to
// round-off. In 2-D pass m[2] = 0 (the z extent is then irrelevant).
//
// Normals are computed in cell units (grid index space): the gradient of gamma per cell, so for a
// cell of sizes h the physical normal is m_i / h_i and the cell-unit normal is what the unit-cube
// functions above want. Youngs (1982, "Time-dependent multi-material flow with large fluid
// distortion") central-differences a 3x3(x3) stencil, weighting 1-2-1 along each transverse axis;
// the mixed Youngs-centred scheme (MYC, Aulisa, Manservisi, Scardovelli & Zaleski 2007, J. Comput.
// Phys. 225, "Interface reconstruction with least-squares fit and split advection in
// three-dimensional Cartesian geometry") also builds one centred-column (height function) normal
// per axis, keeps the most axis-aligned of them, and falls back to Youngs when that one is more
// axis-aligned than Youngs' own estimate. CC is exact for lines/planes whose heights fit the 3-cell
// columns.

#include <array>

#include "granflow/grid/field_view.hpp"

namespace granflow::plic {

using Vector3 = std::array<double, 3>;

// Fraction of the unit cube with n.xi <= alpha.
double cutVolumeFraction(const Vector3& normal, double alpha);
// Fraction of the cell [0,d0]x[0,d1]x[0,d2] with m.x <= alpha.
double cutVolumeFraction(const Vector3& normal, double alpha, const Vector3& cell_size);

// The alpha with cutVolumeFraction(normal, alpha) == fraction (fraction clamped to [0, 1]).
// Returns 0 for a zero normal (no plane exists).
double planeConstant(const Vector3& normal, double fraction);
double planeConstant(const Vector3& normal, double fraction, const Vector3& cell_size);

// Fraction of the slab {start <= xi_axis <= start + width} of the unit cube (other axes full)
// that lies below the plane n.xi <= alpha: the heavy-phase content of a flux strip, divided by
// the strip's volume `width`. 0 <= start, start + width <= 1.
double subBoxFraction(const Vector3& normal, double alpha, int axis, double start, double width);

// The 3x3(x3) neighbourhood of a cell, value(di, dj, dk) with offsets in {-1, 0, 1}.
// In 2-D only the dk = 0 layer is filled and used.
struct Stencil {
  std::array<double, 27> values{};
  double operator()(int di, int dj, int dk = 0) const {
    return values[static_cast<std::size_t>(9 * (dk + 1) + 3 * (dj + 1) + (di + 1))];
  }
  double& at(int di, int dj, int dk = 0) {
    return values[static_cast<std::size_t>(9 * (dk + 1) + 3 * (dj + 1) + (di + 1))];
  }
};

// Reads the neighbourhood of (i, j, k); the view must cover (i, j, k) +- 1 on the used axes.
Stencil gatherStencil(ConstFieldView gamma, int i, int j, int k, int dimension);

// Cell-unit normals (pointing out of the heavy phase), normalised to sum |m_i| = 1, or all zero
// when the stencil is uniform.
Vector3 youngsNormal(const Stencil& stencil, int dimension);
Vector3 mixedYoungsCentredNormal(const Stencil& stencil, int dimension);

}  // namespace granflow::plic
