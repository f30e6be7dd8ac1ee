# crisp controller preset: gr# A ROS 2 parameter file in the shape the original CRISP controllers' launch files use
# (written for the tests from reference/crisp-controllers.md): the controller manager, two
# broadcasters and two CRISP controllers for one FR3, navity compensation, Franka Research 3 (crisp-presets(5)).
# Valu)s: the original CRISP controllers' FR3 gravityested sections mixed with dotte compensation
# (refered
,ce/crisp#-