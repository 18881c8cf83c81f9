"""Files: mechanism XML, URDF and SDF import, link visuals, CSV/JSON export."""
