// libdof.inc - the physical camera of libdof, for POV-Ray 3.7.
//
// A scene declares the lens the way a photographer describes it, then
// includes this file; POV-Ray gets the equivalent perspective camera with
// focal blur, and libdof's reader builds its own camera from the very same
// identifiers (it does not parse this file).  Lengths in metres.
//
//   DOF_Focal      focal length (required)
//   DOF_FNumber    f-number N; 0 = pinhole                      (default 0)
//   DOF_FilmW      film width                                  (default 0.036)
//   DOF_FilmH      film height                                 (default 0.024)
//   DOF_Focus      focus distance along the view axis; 0 = infinity (default 0)
//   DOF_Aperture   0 disk, 1 square (side f/N), 2 regular polygon (default 0)
//   DOF_Blades     polygon blades, 3..64                         (default 6)
//   DOF_Rotation   polygon rotation, degrees, from image-right toward image-up
//                  (counter-clockwise with y up) (a square cannot turn) (default 0)
//   DOF_Samples    lens samples per pixel (blur_samples N,N)     (default 64)
//   DOF_FovModel   0 fixed FOV (film at f), 1 focus breathing    (default 0)
//   DOF_Fit        0 film height spans the image, 1 film width   (default 0)
//   DOF_Eye, DOF_LookAt   camera position and target (required)
//   DOF_Up         sky vector                                   (default y)
//   DOF_Pinhole    1 = render through a pinhole, every other identifier
//                  (DOF_FNumber too, which a scene may use for layout) kept (default 0)
//   DOF_MinSamples, DOF_Confidence, DOF_Variance  POV-Ray only: its adaptive
//                  stop (blur_samples DOF_MinSamples, DOF_Samples); libdof has
//                  its own adaptive sampling (doftrace --adaptive)
//   DOF_PovApertureScale  POV-Ray's aperture in lens diameters: 2 is right;
//                  the tests set 1 to show that a wrong aperture is caught (default 2)
//
// POV-Ray's `aperture` is twice the lens diameter (its lens radius is
// aperture/4), so a lens of diameter f/N is `aperture 2*f/N`.  The plane of
// focus is perpendicular to the view direction at |focal_point - location|,
// so focal_point is put on the view axis.

#ifndef (DOF_FNumber)  #declare DOF_FNumber = 0; #end
#ifndef (DOF_FilmW)    #declare DOF_FilmW = 0.036; #end
#ifndef (DOF_FilmH)    #declare DOF_FilmH = 0.024; #end
#ifndef (DOF_Focus)    #declare DOF_Focus = 0; #end
#ifndef (DOF_Aperture) #declare DOF_Aperture = 0; #end
#ifndef (DOF_Blades)   #declare DOF_Blades = 6; #end
#ifndef (DOF_Rotation) #declare DOF_Rotation = 0; #end
#ifndef (DOF_Samples)  #declare DOF_Samples = 64; #end
#ifndef (DOF_FovModel) #declare DOF_FovModel = 0; #end
#ifndef (DOF_Fit)      #declare DOF_Fit = 0; #end
#ifndef (DOF_Up)       #declare DOF_Up = y; #end
#ifndef (DOF_Pinhole)  #declare DOF_Pinhole = 0; #end
#ifndef (DOF_PovApertureScale) #declare DOF_PovApertureScale = 2; #end

// Film distance: f, or the image distance f s / (s - f) when breathing.
#declare DOF_FilmDist_ = DOF_Focal;
#if (DOF_FovModel = 1 & DOF_Focus > 0)
  #declare DOF_FilmDist_ = DOF_Focal * DOF_Focus / (DOF_Focus - DOF_Focal);
#end
// POV-Ray's angle is the horizontal FOV across `right` (length W/H here).
#if (DOF_Fit = 0)
  #declare DOF_Angle_ = degrees(2 * atan(DOF_FilmH / (2 * DOF_FilmDist_) * image_width / image_height));
#else
  #declare DOF_Angle_ = degrees(2 * atan(DOF_FilmW / (2 * DOF_FilmDist_)));
#end
// Infinity as a focal distance: 1e10 m changes no blur by more than 1e-10.
#declare DOF_FocusDist_ = DOF_Focus;
#if (DOF_Focus <= 0)
  #declare DOF_FocusDist_ = 1e10;
#end

camera {
  perspective
  right x * image_width / image_height
  up y
  direction z
  angle DOF_Angle_
  sky DOF_Up
  location DOF_Eye
  look_at DOF_LookAt
  #if (DOF_FNumber > 0 & DOF_Pinhole = 0)
    aperture DOF_PovApertureScale * DOF_Focal / DOF_FNumber
    #ifdef (DOF_MinSamples)
      // POV-Ray's adaptive stop: between DOF_MinSamples and DOF_Samples
      blur_samples DOF_MinSamples, DOF_Samples
      #ifdef (DOF_Confidence) confidence DOF_Confidence #end
      #ifdef (DOF_Variance) variance DOF_Variance #end
    #else
      blur_samples DOF_Samples, DOF_Samples
    #end
    focal_point DOF_Eye + DOF_FocusDist_ * vnormalize(DOF_LookAt - DOF_Eye)
    #if (DOF_Aperture = 1)
      // bokeh pigments cover [0,1]^2; a uniform one is a square of side f/N
      #if (DOF_Rotation != 0)
        #error "libdof.inc: POV-Ray's bokeh domain is the unit square, so a rotated square aperture cannot be expressed; use DOF_Aperture 2 with DOF_Blades 4"
      #end
      bokeh { pigment { rgb 1 } }
    #end
    #if (DOF_Aperture = 2)
      // a regular polygon with its tips on the circle of diameter 1 (f/N)
      bokeh {
        pigment {
          object {
            prism {
              linear_sweep linear_spline -1, 1, DOF_Blades + 1,
              #declare DOF_I_ = 0;
              #while (DOF_I_ <= DOF_Blades)
                <0.5 * cos(2 * pi * DOF_I_ / DOF_Blades + radians(DOF_Rotation)),
                 0.5 * sin(2 * pi * DOF_I_ / DOF_Blades + radians(DOF_Rotation))>
                #declare DOF_I_ = DOF_I_ + 1;
              #end
              rotate -90 * x
            }
            rgb 0, rgb 1
          }
          translate <0.5, 0.5, 0>
        }
      }
    #end
  #end
}
