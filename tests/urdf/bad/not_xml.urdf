This file is not XML at all: a URDF parser must reject it with an error, not crash.
robot name="not_xml"
  link name="base" < > &
