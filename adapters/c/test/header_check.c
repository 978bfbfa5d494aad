/* <pegnav/pegnav.h> on its own, compiled as strict C99 with every warning an error. */
#include <pegnav/pegnav.h>

int pegnav_header_check(void);
int pegnav_header_check(void) {
  pegnav_command c = {0.0, 0.0, PEGNAV_DRIVING, {0.0, 0.0}};
  return (int)c.state + (int)sizeof(pegnav_scan) * 0 + (int)PEGNAV_OK;
}
