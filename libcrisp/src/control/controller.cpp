#include "crisp/control/controller.hpp"
