"""Default models and textures shipped with pyglet-gait, and the code that generates them."""
