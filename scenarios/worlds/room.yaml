# A small room for a low robot driving an arc: every kind of object and texture the world
# section offers (brick, paint, wood, posters with colour corners, an image, boxes, floor).
world:
  background: [40, 40, 50]
  objects:
    - {type: floor, name: floor, min: [-500, -2500], max: [4000, 2500],
       texture: {type: brick, color: [120, 110, 100], mortar: [70, 70, 70], brick_size: [300, 300], mortar_mm: 6, texel_mm: 4}}
    - {type: wall, name: back_wall, from: [4000, 2500], to: [4000, -2500], height: 2600,
       texture: {type: brick, texel_mm: 3}}
    - {type: wall, name: left_wall, from: [-500, 2500], to: [4000, 2500], height: 2600,
       texture: {type: paint, color: [200, 195, 170], texel_mm: 4}}
    - {type: wall, name: right_wall, from: [4000, -2500], to: [-500, -2500], height: 2600,
       texture: {type: paint, color: [170, 190, 200], texel_mm: 4}}
    - {type: poster, name: checker_poster, from: [3999, 1400], to: [3999, 700], bottom: 500, height: 600,
       corners: true, texture: {type: poster, pattern: checker, cells: [4, 3]}}
    - {type: poster, name: aloe, from: [3999, -300], to: [3999, -1300], bottom: 400, height: 866,
       texture: {type: image, file: aloeL.jpg}}
    - {type: box, name: crate, center: [2200, 600], size: [500, 400, 450], yaw_deg: 20, corners: true,
       texture: {type: wood, scale_mm: 14}}
    - {type: box, name: carton, center: [2800, -700], size: [400, 400, 300], yaw_deg: -10,
       texture: {type: paint, color: [190, 150, 100], noise: 10}}

trajectory:
  frame_rate: 10Hz
  start: {x: 0, y: 0, heading_deg: 0}
  segments:
    - {duration: 2s, speed: 150, turn_rate_deg: 0}
    - {duration: 3s, speed: 100, turn_rate_deg: -6}

stereo:
  mount: {forward: 0, left: 60, height: 400}
  noise_sigma: 2
