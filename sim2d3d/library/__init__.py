"""The project's own scene library: mesh generators, procedural textures and the object catalog."""
