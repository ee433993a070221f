// Registers BlinnPhong by its name, so that scene files ("program": "blinn_phong") and the command
// line (--program blinn_phong) can name it. Compiled into each executable that needs the name: the
// tests and the command line softvs_add_cli builds.
#include "blinn_phong.hpp"

SOFTVS_REGISTER_PROGRAM(lighting::BlinnPhong);
