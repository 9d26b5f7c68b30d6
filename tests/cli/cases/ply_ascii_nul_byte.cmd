# A NUL byte inside an ascii PLY body token is named as such (a message
# is text, which a NUL byte would cut short), at its line.
h='ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n'
printf "$h"'1 2\0003 4\n' | "$QUATROT" -f ply -r z:90; echo $?
printf "$h"'1 \0003 4\n' | "$QUATROT" -f ply -r z:90; echo $?
