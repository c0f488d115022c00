// docs/api.md, "Files": generate a mesh, write it as Medit, read it back
// with its labels, and build the complex. Compiled and run as a test.

#include <dec/generators.hpp>
#include <dec/io/mesh_io.hpp>

#include <cstdio>
#include <iostream>
#include <string>

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : "solid_torus.mesh";
  dec::Mesh mesh = dec::solid_torus(6, 2);  // a box with a square tunnel
  mesh.simplex_labels = Eigen::VectorXi::Constant(mesh.simplices.rows(), 7);  // one region, label 7
  dec::io::write_mesh(path, mesh);          // format from the extension

  const dec::Mesh read = dec::io::read_mesh(path);  // 1-based in the file, 0-based here
  const dec::SimplicialComplex K = read.complex();
  std::cout << path << ": Euler characteristic " << K.euler_characteristic() << ", region label "
            << read.simplex_labels[0] << "\n";
  std::remove(path.c_str());
  return K.euler_characteristic() == 0 && read.simplex_labels[0] == 7 ? 0 : 1;
}
