#include "machine/spec_from_profile.h"

namespace cloudrp::machine {

MachineSpec spec_from_profile(const config::MachineProfile& p) {
  MachineSpec m;
  m.name = p.name;
  m.variable_thickness = p.layers.variable;
  m.min_thickness_mm = p.layers.min_thickness_mm;
  m.max_thickness_mm = p.layers.max_thickness_mm;
  m.thickness_step_mm = p.layers.variable ? p.layers.step_mm : 0.0;
  m.fixed_thickness_mm = p.layers.variable ? 0.0 : p.layers.min_thickness_mm;
  m.envelope_x_mm = p.build_envelope_mm[0];
  m.envelope_y_mm = p.build_envelope_mm[1];
  m.envelope_z_mm = p.build_envelope_mm[2];
  if (p.timing) {
    m.layer_time_s = p.timing->layer_s;
    m.area_time_s_per_mm2 = p.timing->area_s_per_mm2;
    m.contour_time_s_per_mm = p.timing->contour_s_per_mm;
    m.timing_assumed = false;
  }
  m.scan = p.scan;
  m.scan_in_send = p.scan && p.scan_in_send;
  m.takes_vectors = p.scan.has_value();
  return m;
}

}  // namespace cloudrp::machine
