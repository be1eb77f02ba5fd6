// Names the parts of a CAD file: STEP and BREP carry no physical groups, so a .geo merges the file
// and declares them. t_section.brep is t_section.geo's geometry exported by gmsh (-0 -o x.brep).
SetFactory("OpenCASCADE");
Merge "t_section.brep";
Physical Surface("flange") = {1};
Physical Surface("web") = {2};
Mesh.MeshSizeMax = 1;
