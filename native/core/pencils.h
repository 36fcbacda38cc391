// SPDX-License-Identifier: GPL-3.0-or-later
/// @file pencils.h
/// @brief A pencil as the document defines it: its colour and its lead.
#pragma once

#include <string>

#include "core/optics.h"

namespace pencilvox {

struct Pencil {
  std::string name;
  KubelkaMunk km;              ///< K and S per unit pigment amount
  double hardness = 0.5;       ///< 0 soft (lays down much pigment) .. 1 hard
  double binder = 0.5;         ///< bonding agent: adhesion and resistance to water
  double water_soluble = 0.0;  ///< 0 dry pencil .. 1 fully water-soluble
};

/// One unit amount of the pencil's pigment, with all its extensive channels.
inline PigmentVoxel unit_pigment(const Pencil& p) {
  return {1.f, p.km.k, p.km.s, static_cast<float>(p.water_soluble), static_cast<float>(p.binder)};
}

}  // namespace pencilvox
