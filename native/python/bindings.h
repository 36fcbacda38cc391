// SPDX-License-Identifier: GPL-3.0-or-later
/// @file bindings.h
/// @brief One binding function per core area; module.cpp calls them all.
#pragma once

#include <pybind11/pybind11.h>

#include "core/progress.h"

namespace pencilvox::python {

void bind_accessibility(pybind11::module_& m);
void bind_canvas(pybind11::module_& m);
void bind_drawing(pybind11::module_& m);
void bind_files(pybind11::module_& m);
void bind_preview(pybind11::module_& m);

/// The sink of a call's optional `progress` argument.
inline ProgressSink& sink_of(PolledProgress* p) { return p ? static_cast<ProgressSink&>(*p) : null_progress(); }

}  // namespace pencilvox::python
