// Small plugins for the firmware tests, in static builds (GNC_PLUGIN_STATIC), defined in
// test_plugins.cpp: a hold-point guidance, an estimator with a debug signal, a controller that
// records its flight time, and one whose init fails; and an entry listing them.
#pragma once

#include "gnclab/plugin_api.h"

extern "C" {
extern const gnc_plugin_descriptor gnc_plugin_descriptor_TestHold;
extern const gnc_plugin_descriptor gnc_plugin_descriptor_TestBaro;
extern const gnc_plugin_descriptor gnc_plugin_descriptor_TestTrim;
extern const gnc_plugin_descriptor gnc_plugin_descriptor_TestFailing;
}

// The four as one library's archive entry lists them (what a StaticPlugin refers to).
extern const gnc_plugin_entry test_plugins_entry;

namespace test_plugins {
// The flight time the TestTrim controller last saw, and its gain parameter.
inline float last_time_s = -1;
inline float last_gain = 0;
}  // namespace test_plugins
