#pragma once
// The atmospheric surface condition of the Richards solver (a `type: atmospheric` side or
// patch; the HYDRUS / ParFlow rain-ponding switch), pure functions of one face, and the
// Green-Ampt ponding time it is checked against.
//
// A face gets the potential flux r (rain > 0, evaporation < 0, m³/s through the face) as long
// as the soil can take or give it; q(h_b) is the flux the face carries when held at head h_b
// (the solver's Dirichlet law, increasing in h_b):
//
//   q = r        where q(h_min) <= r <= q(h_pond)   (flux-controlled: the surface head lies
//                                                     between the limits)
//   q = q(h_pond) where r > q(h_pond)               (ponded: the surface is held at the ponding
//                                                     head h_pond, the rest r − q runs off)
//   q = q(h_min)  where r < q(h_min)                (dry: evaporation limited by the limiting
//                                                     suction h_min)
//
// i.e. q = clamp(r, q(h_min), q(h_pond)), decided face by face at every residual evaluation as
// the seepage face is.
//
// Green-Ampt (1911) with Mein & Larson's (1973) ponding time under constant rain r > Ks on a
// uniform initial head h_i: the infiltrated depth at ponding and the time,
//
//   F_p = G Δθ / (r / Ks − 1),   t_p = F_p / r,   Δθ = θs − θ(h_i),
//   G = ∫_{h_i}^{0} K(h) / Ks dh   (the capillary drive, the mean suction at the wetting front)
//
// and no ponding ever for r <= Ks.

#include "granflow/physics/soil_water_retention.hpp"

namespace granflow {

enum class AtmosphericMode { Flux, Ponded, Dry };

// Which branch a face takes, from its potential flux and its fluxes at the two limiting heads.
inline AtmosphericMode atmosphericMode(double potential, double q_dry, double q_ponded) {
  if (potential > q_ponded) return AtmosphericMode::Ponded;
  if (potential < q_dry) return AtmosphericMode::Dry;
  return AtmosphericMode::Flux;
}

// G of the formula above (m), by the midpoint rule on `intervals` pieces of [h_i, 0].
double capillaryDrive(const SoilHydraulics& soil, double initial_head, int intervals = 100000);

// t_p (s) under rain `rain` (m/s); +inf for rain <= Ks.
double greenAmptPondingTime(const SoilHydraulics& soil, double initial_head, double rain);

}  // namespace granflow
