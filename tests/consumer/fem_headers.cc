// Every header cmake/install.cmake installs for the plate, from the installed tree alone.
#include "fem/failure_criteria.h"
#include "fem/laminate.h"
#include "fem/library_messages.h"
#include "fem/plate_command.h"
#include "fem/plate_model.h"
#include "fem/plate_parameters.h"
#include "fem/ply_damage.h"
#include "fem/ranks.h"
