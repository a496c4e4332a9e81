# The library mixer tap's lever, pointing at the camera, turned 45 deg or more so its knob goes left in the picture.
family: turn
side: left
