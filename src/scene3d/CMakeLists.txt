# The 3-D scene of a study as glTF (GLB): tinygltf (Debian's shared library) stays in scene3d.cpp;
# OpenSSL's base64 for the report's embedded GLB.
find_package(OpenSSL REQUIRED)
pipeclimb_library(scene3d SOURCES scene3d.cpp
  DEPS core network pcf geometry robot kinematics mechanics dynamics multibody verdicts records study
  PRIVATE_LIBS TinyGLTF::TinyGLTF OpenSSL::Crypto)
