# The escape layer (escape.hpp, opt-in): boundary following after 15 s without progress.
controller: {escape: true}
