// An unstructured tetrahedral mesh of the half block (x <= W/2) with one pillar
// (n_x = 1, phi = 0.5, depth d = H/2), made by gmsh from its CAD kernel, for
// `groove simulate --mesh` and example 3: gmsh -3 ex3_block.geo -o block.msh
// The physical groups and numbers are those of docs/meshes.md.
SetFactory("OpenCASCADE");
W = 1; L = 4; H = 1; d = 0.5; lg = 0.5;  // lg: the groove width, phi = lg / W
h = 0.25;                                // target element size
Box(1) = {lg / 2, 0, 0, W / 2 - lg / 2, L, d};  // the half pillar under the centre
Box(2) = {0, 0, d, W / 2, L, H - d};            // the block above the groove
BooleanFragments{ Volume{1}; Delete; }{ Volume{2}; Delete; }
e = 1e-6;
Physical Volume("volume", 1) = Volume{:};
Physical Surface("contact", 1) = Surface In BoundingBox{-e, -e, -e, W / 2 + e, L + e, e};
Physical Surface("top", 2) = Surface In BoundingBox{-e, -e, H - e, W / 2 + e, L + e, H + e};
Physical Surface("plate", 3) = Surface In BoundingBox{-e, -e, H / 2 - e, W / 2 + e, e, H + e};
Physical Surface("symmetry", 4) = Surface In BoundingBox{W / 2 - e, -e, -e, W / 2 + e, L + e, H + e};
Mesh.CharacteristicLengthMax = h;
