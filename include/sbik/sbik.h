/* sbik.h - everything an application needs from sbik. */
#ifndef SBIK_H
#define SBIK_H

#include "sbik_config.h"
#include "sbik_types.h"
#include "sbik_linalg.h"
#include "sbik_solver.h"
#include "sbik_rate.h"
#include "sbik_chain.h"

#define SBIK_VERSION "0.1.0"

#endif /* SBIK_H */
