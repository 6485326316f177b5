// Developer driver (SOFTIMPACT_FEM_ONLY builds): `softimpact_plate_dev plate FILE.prm`, the plate
// on its own while the rest is being edited.
#include "dem/io.h"
#include "fem/plate_command.h"

int main(int argc, char** argv) {
  return softimpact::fem::plate_command(argc, argv, softimpact::dem::write_text_atomically);
}
