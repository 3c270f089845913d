# A closed interval [start, end] of the path parameter on which the path
# collides. Path parameter as in Contact.msg.
float64 start
float64 end
