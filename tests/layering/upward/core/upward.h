// SPDX-License-Identifier: MIT
// Fixture of the layering check (not compiled): core/ including sim/ points up, so
// `layers.check_rejects_an_upward_include` expects CheckLayers.cmake to fail on this folder.
#pragma once
#include "quadcert/sim/down.h"
