# dec::cgal: tetrahedralisation with CGAL (GPL-3.0-or-later parts of CGAL:
# Mesh_3, Triangulation_3, Polygon_mesh_processing). In progress.
