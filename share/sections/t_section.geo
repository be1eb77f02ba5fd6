// A small T-section for `type: import` (and its unit test): flange 20 x 2 on top of a 2 x 8 web,
// in the z = 0 plane of the file (file y = section z). Its physical surfaces become the parts.
SetFactory("OpenCASCADE");
Rectangle(1) = {-10, 8, 0, 20, 2};  // flange: x in [-10, 10], y in [8, 10]
Rectangle(2) = {-1, 0, 0, 2, 8};    // web:    x in [-1, 1],   y in [0, 8]
// Fragments make the web's top edge a curve of the flange too, so both share its nodes.
BooleanFragments{ Surface{1}; Delete; }{ Surface{2}; Delete; }
Physical Surface("flange") = {1};
Physical Surface("web") = {2};
Mesh.MeshSizeMax = 1;
