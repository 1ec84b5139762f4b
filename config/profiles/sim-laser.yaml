# A variable-thickness laser powder-bed machine, simulated (issue 13, docs/vectors.md).
# Layers 0.02–0.2 mm in 1 µm steps: the common 20–50 µm of laser powder-bed fusion and the
# thicker layers a shape-tolerance slicer picks on flat walls, melted through by scanning
# slower (the energy density E = P / (v · h · t) is held at its reference value).
name: sim-laser
connection: tcp://127.0.0.1:1502
timeouts:
  response_ms: 1000
  retries: 3
layers:
  variable: true
  min_thickness: 0.02
  max_thickness: 0.2
  step: 0.001
build_envelope: [250, 250, 300]
# Recoat and settle per layer; the scan time itself comes from the vectors.
timing:
  layer_s: 9
scan:
  spot: 0.1                 # beam diameter, mm: contours move in by 0.05 mm
  contours: 1
  hatch_spacing: 0.1        # mm, kept at every thickness
  rotation: 67              # degrees per layer
  strategy: meander
  jump_speed: 5000          # mm/s, galvanometer jumps
  # Reference exposure at 0.04 mm: 200 W at 1000 mm/s with 0.1 mm hatches gives
  # E = 200 / (1000 · 0.1 · 0.04) = 50 J/mm³, inside the 40–70 J/mm³ window reported for
  # Ti-6Al-4V and AlSi10Mg on 200–400 W machines at 30–50 µm layers (docs/vectors.md).
  reference_thickness: 0.04
  hatch: {power: 200, speed: 1000}
  contour: {power: 150, speed: 800}   # slower, lower power outline for the surface
  laser: {min_power: 20, max_power: 400, min_speed: 100, max_speed: 4000}
  adjust: speed             # the speed follows the thickness; power only at a speed limit
  in_send: true
