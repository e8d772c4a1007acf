# A closed 4 m x 4 m room for the loop experiment (room_loop.yaml): the robot circles its middle,
# so every wall comes into view and, after one lap, the first walls again (loop closure). Walls are
# matt paint with little texture; the corners the robot maps are those of the posters, the door, the
# switches and the boxes, placed so that some stand in view at every heading, at 1.2-3 m.
# World frame: x, y on the floor, z up, mm; the robot starts at the origin heading +x and turns left
# around (0, 800).
world:
  background: [30, 30, 35]
  objects:
    - {type: floor, name: floor, min: [-2000, -1200], max: [2000, 2800],
       texture: {type: paint, color: [120, 112, 100], noise: 6, texel_mm: 5}}
    - {type: wall, name: east_wall, from: [2000, -1200], to: [2000, 2800], height: 2500,
       texture: {type: paint, color: [190, 186, 170], noise: 4, scale_mm: 50, texel_mm: 4, seed: 3}}
    - {type: wall, name: north_wall, from: [2000, 2800], to: [-2000, 2800], height: 2500,
       texture: {type: paint, color: [170, 185, 195], noise: 4, scale_mm: 50, texel_mm: 4, seed: 4}}
    - {type: wall, name: west_wall, from: [-2000, 2800], to: [-2000, -1200], height: 2500,
       texture: {type: paint, color: [195, 180, 165], noise: 4, scale_mm: 50, texel_mm: 4, seed: 5}}
    - {type: wall, name: south_wall, from: [-2000, -1200], to: [2000, -1200], height: 2500,
       texture: {type: paint, color: [175, 195, 175], noise: 4, scale_mm: 50, texel_mm: 4, seed: 6}}
    # East wall (ahead at the start).
    - {type: poster, name: east_checker, from: [1999, 250], to: [1999, -350], bottom: 200, height: 450,
       corners: true, texture: {type: poster, pattern: checker, cells: [4, 3]}}
    - {type: poster, name: east_quadrants, from: [1999, 1500], to: [1999, 1000], bottom: 250, height: 400,
       corners: true, texture: {type: poster, pattern: quadrants}}
    - {type: box, name: east_crate, center: [1500, 2100], size: [400, 400, 350], yaw_deg: 15, corners: true,
       texture: {type: wood, scale_mm: 14}}
    # North wall.
    - {type: door, name: north_door, center: [300, 2800], facing_deg: 270, width: 910, height: 2045,
       frame_width: 70, handle_side: right, handle_height: 1050}
    - {type: poster, name: north_checker, from: [-800, 2799], to: [-1400, 2799], bottom: 150, height: 450,
       corners: true, texture: {type: poster, pattern: checker, cells: [3, 2]}}
    # West wall.
    - {type: poster, name: west_checker, from: [-1999, 1400], to: [-1999, 1900], bottom: 200, height: 500,
       corners: true, texture: {type: poster, pattern: checker, cells: [3, 3]}}
    - {type: poster, name: west_stripes, from: [-1999, 0], to: [-1999, 500], bottom: 250, height: 400,
       corners: true, texture: {type: poster, pattern: quadrants}}
    - {type: box, name: west_carton, center: [-1500, -600], size: [400, 400, 300], yaw_deg: -10, corners: true,
       texture: {type: paint, color: [190, 150, 100], noise: 10}}
    # South wall.
    - {type: poster, name: south_checker, from: [-300, -1199], to: [300, -1199], bottom: 200, height: 450,
       corners: true, texture: {type: poster, pattern: checker, cells: [4, 3]}}
    - {type: panel, name: south_switch, from: [1200, -1199], to: [1280, -1199], bottom: 300, height: 120,
       standoff: 8, corners: true, texture: {type: solid, color: [245, 243, 235]}}
