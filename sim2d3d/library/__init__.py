"""The project's own asset library: procedural textures, generated meshes and the objects built from them."""
