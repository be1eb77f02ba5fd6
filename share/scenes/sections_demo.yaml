# Every cross-section type, and nothing else: `peribeam section share/scenes/sections_demo.yaml`
# meshes them, prints area, centroid and second moments, and writes section_<name>.vtu files.
# Units: mm. `peribeam describe i_section` (etc.) lists every parameter.
title: cross-section gallery
sections:
  # The seed-like I-beam (docs/seed_ibeam.md): L9, 5 + 5 + 4 cells, 87 nodes, area 369.
  ibeam: {type: i_section, flange_width: 41, flange_thickness: 3, web_thickness: 3, height: 47,
          mesh: {element: L9, divisions: {flange: [2, 1, 2], flange_thickness: 1, web: 4}}}
  square: {type: rectangle, width: 100, height: 100, mesh: {element: L9, divisions: {x: 4, z: 4}}}
  channel: {type: c_section, flange_width: 40, flange_thickness: 4, web_thickness: 3, height: 80,
            mesh: {element: L9, element_size: 5}}
  tee: {type: t_section, flange_width: 60, flange_thickness: 5, web_thickness: 4, height: 50,
        mesh: {element: L16, divisions: {flange: [3, 1, 3], web: 5}}}
  angle: {type: l_section, width: 50, height: 80, thickness: 5, mesh: {element: L4, element_size: 2.5}}
  tube: {type: box, width: 60, height: 100, flange_thickness: 4, web_thickness: 3,
         mesh: {divisions: {width: 6, height: 10}}}
  shaft: {type: circle, radius: 10, mesh: {element: L9, divisions: {circumferential: 16, radial: 2}}}
  pipe: {type: annulus, outer_radius: 10, inner_radius: 8, mesh: {element: L16, divisions: {circumferential: 24, radial: 1}}}
  plate: {type: polygon, points: [0, 0, 40, 0, 40, 10, 10, 25, 0, 25], part: plate, mesh: {element_size: 4}}
  stiffened: {type: union, mesh: {element: L9, element_size: 2},
              parts: [{name: skin, shape: rectangle, x: [-30, 30], z: [0, 2], groups: [panel]},
                      {name: stringer, shape: rectangle, x: [-1, 1], z: [2, 12], groups: [panel]},
                      {name: cap, shape: polygon, points: [-5, 12, 5, 12, 5, 14, -5, 14], groups: [panel]}]}
  imported: {type: import, file: ../sections/t_section.geo, mesh: {element: L9}}
