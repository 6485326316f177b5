// Developer driver (SOFTIMPACT_FEM_ONLY builds): `softimpact_plate_dev plate FILE.prm`.
#include "fem/plate_command.h"

int main(int argc, char** argv) {
  return softimpact::fem::plate_command(argc, argv);
}
