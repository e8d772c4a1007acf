# cam_left shows an image file that is not 640x480: robot-vp must stop with exit 2 naming it.
name: bad_camera_image
firmware: camera_demo
time_limit: 10ms
cam_left:
  source: files
  images: tiny.pgm
