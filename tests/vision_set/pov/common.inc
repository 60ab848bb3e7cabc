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
#declare P_GrassGreen = pigment { granite scale 0.018 turbulence 0.4
  colour_map { [0.00 rgb <0.020,0.040,0.010>] [0.35 rgb <0.045,0.090,0.022>]
               [0.70 rgb <0.075,0.150,0.038>] [1.00 rgb <0.130,0.230,0.065>] } }
#declare P_GrassDry = pigment { granite scale 0.018 turbulence 0.4
  colour_map { [0.00 rgb <0.060,0.060,0.025>] [0.50 rgb <0.140,0.130,0.060>]
               [1.00 rgb <0.240,0.210,0.100>] } }
#declare P_Soil = pigment { granite scale 0.01
  colour_map { [0.0 rgb <0.05,0.04,0.03>] [1.0 rgb <0.11,0.09,0.06>] } }
#declare T_Grass = texture {
  pigment { bozo scale 1.6 turbulence 0.7 octaves 4
    pigment_map { [0.00 P_GrassGreen] [0.55 P_GrassGreen] [0.80 P_GrassDry]
                  [0.92 P_GrassDry] [1.00 P_Soil] } translate GSEED }
  normal { wrinkles 0.9 scale 0.012 translate GSEED }
  finish { F_M } }

// ---------------------------------------------------------------- tarmac
#declare P_TarA = pigment { granite scale 0.010
  colour_map { [0.00 rgb 0.030] [0.45 rgb 0.055] [0.80 rgb 0.085] [0.93 rgb 0.150] [1.00 rgb 0.260] } }
#declare P_TarB = pigment { granite scale 0.012
  colour_map { [0.00 rgb 0.050] [0.45 rgb 0.085] [0.80 rgb 0.120] [0.93 rgb 0.190] [1.00 rgb 0.300] } }
#declare T_Tarmac = texture {
  pigment { bozo scale 2.5 turbulence 0.5
    pigment_map { [0.0 P_TarA] [0.6 P_TarA] [1.0 P_TarB] } translate GSEED }
  normal { granite 0.35 scale 0.008 translate GSEED }
  finish { F_M } }

// ---------------------------------------------------------------- gravel
#declare P_Stones = pigment { crackle solid scale 0.04
  colour_map { [0.00 rgb <0.17,0.16,0.14>] [0.30 rgb <0.22,0.21,0.19>]
               [0.65 rgb <0.28,0.27,0.25>] [1.00 rgb <0.36,0.35,0.32>] } }
#declare T_Gravel = texture {
  pigment { crackle scale 0.04
    pigment_map { [0.00 rgb 0.09] [0.06 P_Stones] [1.00 P_Stones] } translate GSEED }
  normal { crackle 0.6 scale 0.04 translate GSEED }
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
