# Tags laid on the floor of the 6 m x 4 m arena of the paper's scenarios, for
# `smbc calibrate floor` and `smbc calibrate check`: id, centre (m), the direction the tag's top
# row faces (deg, counter-clockwise from floor +x), size (the black square's edge, m).
# Print them with: smbc tags --family tag36h11 --ids 20-25 --size-mm 150 --out tags/
family: tag36h11
tags:
  - {id: 20, x: 0.3, y: 0.3, yaw_deg: 90, size: 0.15}
  - {id: 21, x: 3.0, y: 0.3, yaw_deg: 90, size: 0.15}
  - {id: 22, x: 5.7, y: 0.3, yaw_deg: 90, size: 0.15}
  - {id: 23, x: 0.3, y: 3.7, yaw_deg: 90, size: 0.15}
  - {id: 24, x: 3.0, y: 3.7, yaw_deg: 90, size: 0.15}
  - {id: 25, x: 5.7, y: 3.7, yaw_deg: 90, size: 0.15}
