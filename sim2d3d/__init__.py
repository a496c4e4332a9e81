"""sim2d3d: does a vision-language model's 2D affordance box and trace work on a robot?"""

__version__ = "0.1.0"
