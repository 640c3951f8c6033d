// A ULog log as a MATLAB .mat file (level 5, written with libmatio): one struct per topic,
// named as the topic (`<topic>_<multi_id>` for a second instance), each field a column vector
// of the field's own type (double, single, uint8, uint16, uint32, uint64, ...) holding every
// record in order. Loads in MATLAB and Octave (`load log.mat; plot(imu.t_s, imu.accel_z_m_s2)`)
// and in SciPy (scipy.io.loadmat). The header text is fixed (no date): the same log gives the
// same bytes.
#pragma once

#include <filesystem>

#include "log/ulog_reader.hpp"

namespace gnc::ulog {

// Throws gnc::Error naming the file when it cannot be written.
void export_mat(const Log& log, const std::filesystem::path& file);

}  // namespace gnc::ulog
