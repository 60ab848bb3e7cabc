// Scene template shared by every image of the vision test set.
// The generated per-image file declares, before including this file:
//   SKY   ambient (sky) term, PADW / PADB pad white / black reflectance,
//   GSEED a translation that decorrelates the ground textures between images.
// Units: metres.  POV-Ray axes: x = pad x, y = pad z (up), z = pad y.
// All materials are matte (Lambertian diffuse 1, no specular): a point lit by
// the sun of irradiance I at incidence theta has  rho * (SKY + I cos theta),
// a shadowed point rho * SKY.

#declare F_M = finish { ambient SKY diffuse 1 specular 0 phong 0 reflection 0 }
#declare F_ID = finish { ambient 1 diffuse 0 specular 0 phong 0 reflection 0 }

// ---------------------------------------------------------------- grass
// fine blades (granite, 1.8 cm) of moderate contrast, clumps (bozo, 12 cm),
// dry and bare patches (bozo, 1.6 m)
#declare P_GrassGreen = pigment { granite scale 0.018 turbulence 0.4
  colour_map { [0.00 rgb <0.055,0.105,0.027>] [0.40 rgb <0.066,0.127,0.033>]
               [0.75 rgb <0.077,0.150,0.039>] [1.00 rgb <0.100,0.185,0.050>] } }
#declare P_GrassDry = pigment { granite scale 0.018 turbulence 0.4
  colour_map { [0.00 rgb <0.105,0.100,0.045>] [0.50 rgb <0.130,0.120,0.055>]
               [1.00 rgb <0.165,0.150,0.072>] } }
#declare P_Soil = pigment { granite scale 0.01
  colour_map { [0.0 rgb <0.06,0.05,0.035>] [1.0 rgb <0.10,0.085,0.06>] } }
#declare P_Clumps = pigment { bozo scale 0.12
  pigment_map { [0.0 P_GrassGreen scale 0.8] [1.0 P_GrassGreen scale 1.2 rotate 40 translate 3] } }
#declare T_Grass = texture {
  pigment { bozo scale 1.6 turbulence 0.7 octaves 4
    pigment_map { [0.00 P_Clumps] [0.55 P_Clumps] [0.80 P_GrassDry]
                  [0.92 P_GrassDry] [1.00 P_Soil] } translate GSEED }
  normal { wrinkles 0.6 scale 0.012 translate GSEED }
  finish { F_M } }

// ---------------------------------------------------------------- tarmac
// fine aggregate (granite, 1 cm) of low contrast with rare light stones,
// stains (bozo, 0.4 m) and patches (bozo, 2.5 m)
#declare P_TarA = pigment { granite scale 0.010
  colour_map { [0.00 rgb 0.080] [0.50 rgb 0.089] [0.85 rgb 0.099] [0.95 rgb 0.130] [1.00 rgb 0.200] } }
#declare P_TarB = pigment { granite scale 0.012
  colour_map { [0.00 rgb 0.106] [0.50 rgb 0.116] [0.85 rgb 0.127] [0.95 rgb 0.160] [1.00 rgb 0.240] } }
#declare P_TarC = pigment { granite scale 0.010
  colour_map { [0.00 rgb 0.055] [0.50 rgb 0.066] [0.85 rgb 0.080] [1.00 rgb 0.120] } }
#declare T_Tarmac =
  texture {
    pigment { bozo scale 2.5 turbulence 0.5
      pigment_map { [0.0 P_TarA] [0.45 P_TarA] [0.75 P_TarB] [1.0 P_TarB] } translate GSEED }
    normal { granite 0.15 scale 0.008 translate GSEED }
    finish { F_M } }
  texture {
    pigment { bozo scale 0.4 turbulence 0.8
      pigment_map { [0.0 P_TarC] [0.15 P_TarC] [0.25 rgbt <0,0,0,1>] [1.0 rgbt <0,0,0,1>] } translate GSEED*1.7 }
    finish { F_M } }

// ---------------------------------------------------------------- gravel
// stones (crackle cells, 4.5 cm) with dark joints
#declare P_Stones = pigment { crackle solid scale 0.045
  colour_map { [0.00 rgb <0.19,0.18,0.16>] [0.30 rgb <0.23,0.22,0.20>]
               [0.65 rgb <0.27,0.26,0.24>] [1.00 rgb <0.32,0.31,0.29>] } }
#declare T_Gravel = texture {
  pigment { crackle scale 0.045
    pigment_map { [0.00 rgb 0.14] [0.06 P_Stones] [1.00 P_Stones] } translate GSEED }
  normal { crackle 0.35 scale 0.045 translate GSEED }
  finish { F_M } }

// ---------------------------------------------------------------- helicopter
// A small unmanned helicopter (about 3.1 m rotor), local axes: x forward,
// y up, origin on the ground between the skids.  ROTOR: blade angle (deg).
#macro Heli(ROTOR, BODY)
union {
  sphere { 0, 1 scale <1.00, 0.40, 0.33> translate <0.20, 0.55, 0> }
  box { <-0.60, 0.25, -0.28>, <0.70, 0.80, 0.28> }
  cylinder { <-0.50, 0.65, 0>, <-2.10, 0.72, 0>, 0.07 }
  box { <-2.18, 0.55, -0.012>, <-1.92, 1.05, 0.012> }
  cylinder { <0, 0.80, 0>, <0, 1.06, 0>, 0.04 }
  box { <-1.55, 1.05, -0.05>, <1.55, 1.07, 0.05> rotate y*ROTOR }
  cylinder { <-0.75, 0.02, -0.45>, <0.85, 0.02, -0.45>, 0.022 }
  cylinder { <-0.75, 0.02,  0.45>, <0.85, 0.02,  0.45>, 0.022 }
  cylinder { <-0.40, 0.02, -0.45>, <-0.35, 0.30, -0.22>, 0.02 }
  cylinder { < 0.45, 0.02, -0.45>, < 0.40, 0.30, -0.22>, 0.02 }
  cylinder { <-0.40, 0.02,  0.45>, <-0.35, 0.30,  0.22>, 0.02 }
  cylinder { < 0.45, 0.02,  0.45>, < 0.40, 0.30,  0.22>, 0.02 }
  texture { BODY }
}
#end
