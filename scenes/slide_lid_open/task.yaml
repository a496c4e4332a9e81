# The library box's lid, shut, slid along its rail at least 0.6 of its 0.12 m travel open.
family: slide
to: open
