// Key functions of the exception classes: see errors.hpp.
#include "qplan/errors.hpp"

namespace qplan {
Error::~Error() = default;
ConfigError::~ConfigError() = default;
FileFormatError::~FileFormatError() = default;
NonFiniteError::~NonFiniteError() = default;
PluginError::~PluginError() = default;
PluginNotFoundError::~PluginNotFoundError() = default;
PluginKindError::~PluginKindError() = default;
PluginAbiError::~PluginAbiError() = default;
PluginSymbolError::~PluginSymbolError() = default;
PluginConfigureError::~PluginConfigureError() = default;
}  // namespace qplan
