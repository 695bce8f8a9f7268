uint8 STARTED=0
uint8 ENDED=1
uint8 ROBOT_FAILED=2
uint8 ROBOT_JOINED=3
uint8 ROBOT_LEFT=4
uint8 ROBOT_REVIVED=5
uint8 SHEEP_ENTERED_ZONE=6
uint8 SHEEP_LEFT_ZONE=7
uint8 COMMAND_DEADLINE_MISSED=8
uint8 CONTROLLER_LOST=9
uint8 CONTROLLER_JOINED=10
uint64 tick
builtin_interfaces/Time stamp   # sim time
uint8 kind                      # one of the constants above
uint32 robot_id                 # robot concerned, 0 if none
string detail
